// core/isolated_call.h: whatever the work in the child does, the caller gets a value or an Error.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "core/isolated_call.h"

using namespace hybrid;

TEST(IsolatedCall, ReturnsTheChildsBytes) {
  std::string big(3 << 20, 'x');  // more than a pipe holds: the parent must drain while the child writes
  big[12345] = '\0';
  auto r = runIsolated([&]() -> Expected<std::string> { return big; });
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_EQ(*r, big);
}

TEST(IsolatedCall, PassesTheWorksErrorOn) {
  auto r = runIsolated([]() -> Expected<std::string> { return Error{"", "grid 'a'", "is empty"}; });
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().what, "grid 'a': is empty");
}

TEST(IsolatedCall, AnAbortBecomesAnErrorWithTheLastLineOnStderr) {
  auto r = runIsolated([]() -> Expected<std::string> {
    std::fprintf(stderr, "first line\nlib.cc:12: f: Assertion `index < size' failed.\n");
    std::abort();
  });
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().what.find("crashed (Aborted)"), std::string::npos) << r.error().what;
  EXPECT_NE(r.error().what.find("Assertion `index < size' failed."), std::string::npos) << r.error().what;
  EXPECT_EQ(r.error().what.find("first line"), std::string::npos);
}

TEST(IsolatedCall, ASegfaultBecomesAnError) {
  auto r = runIsolated([]() -> Expected<std::string> {
    std::raise(SIGSEGV);
    return std::string("unreachable");
  });
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().what.find("crashed (Segmentation fault)"), std::string::npos) << r.error().what;
}

TEST(IsolatedCall, AHangIsStoppedAtTheTimeLimit) {
  IsolationLimits limits;
  limits.seconds = 0.5;
  auto start = std::chrono::steady_clock::now();
  auto r = runIsolated([]() -> Expected<std::string> {
    for (;;) pause();
  }, limits);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().what.find("did not finish"), std::string::npos) << r.error().what;
  EXPECT_LT(s, 5.0);
}

TEST(IsolatedCall, OutputBeyondTheLimitIsRefused) {
  IsolationLimits limits;
  limits.maxOutputBytes = 1 << 20;
  auto r = runIsolated([]() -> Expected<std::string> { return std::string(4 << 20, 'y'); }, limits);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().what.find("more than 1 MiB"), std::string::npos) << r.error().what;
}

TEST(IsolatedCall, OutOfMemoryIsAnError) {
  auto r = runIsolated([]() -> Expected<std::string> { throw std::bad_alloc(); });
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().what.find("out of memory"), std::string::npos) << r.error().what;
}
