#pragma once
// Runs a piece of work in a child process, so that a library which aborts, crashes, hangs or
// exhausts memory on bad input (OpenVDB as packaged keeps its assertions, and allocates whatever a
// corrupt length field asks for) cannot take the engine with it: such an end becomes an Error.
#include <cstdint>
#include <functional>
#include <string>

#include "core/error.h"

namespace hybrid {

struct IsolationLimits {
  double seconds = 60;                    // then the child is killed
  // What the child may map beyond what it inherits (RLIMIT_AS; not under sanitizers, whose shadow
  // memory needs more). A corrupt length then fails fast instead of paging gigabytes in.
  uint64_t addressSpaceBytes = 1ull << 30;
  size_t maxOutputBytes = size_t(1) << 30;
};

// Returns what `work` returned in the child, or an Error (no file named: the caller adds it) with
// the message `work` reported, or a predicate on how the child ended ("crashed (Aborted): <the last
// line it wrote to stderr, an assertion's text say>", "did not finish in 60 s (stopped)", ...).
Expected<std::string> runIsolated(const std::function<Expected<std::string>()>& work, const IsolationLimits& limits = {});

}  // namespace hybrid
