#include "core/isolated_call.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define HYBRID_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HYBRID_UNDER_ASAN 1
#endif
#endif
#ifdef HYBRID_UNDER_ASAN
#include <sanitizer/common_interface_defs.h>
#endif

#ifdef HYBRID_UNDER_ASAN
// Sanitizer builds cannot cap the child with RLIMIT_AS (the shadow memory needs terabytes of
// address space): a single allocation over 256 MiB ends the child at once (ASan's out-of-memory
// report) instead of paging gigabytes in until the time limit.
extern "C" const char* __asan_default_options() { return "max_allocation_size_mb=256:allocator_may_return_null=1"; }
#endif

namespace hybrid {
namespace {

bool writeAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    ssize_t n = write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= size_t(n);
  }
  return true;
}

// In the child: a crash ends the child plainly. The fuzzer's and the sanitizers' handlers, inherited
// from the parent, would otherwise report it (and write a crash file) as if the parent had crashed.
void becomeDisposable(const IsolationLimits& limits) {
  for (int s : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGTRAP}) signal(s, SIG_DFL);
#ifdef HYBRID_UNDER_ASAN
  __sanitizer_set_death_callback(nullptr);
  (void)limits;
#else
  // The budget comes on top of what the child inherits (the parent's mappings count too).
  unsigned long long pages = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  rlim_t cap = rlim_t(pages) * rlim_t(sysconf(_SC_PAGESIZE)) + limits.addressSpaceBytes;
  rlimit as{cap, cap};
  setrlimit(RLIMIT_AS, &as);
#endif
  rlimit core{0, 0};
  setrlimit(RLIMIT_CORE, &core);
}

[[noreturn]] void runChild(const std::function<Expected<std::string>()>& work, const IsolationLimits& limits, int out) {
  becomeDisposable(limits);
  char status = 'E';
  std::string payload;
  try {
    Expected<std::string> r = work();
    if (r) {
      status = 'O';
      payload = std::move(*r);
    } else {
      payload = r.error().message();
    }
  } catch (const std::bad_alloc&) {
    payload = "out of memory (a corrupt size?)";
  } catch (const std::exception& e) {
    payload = e.what();
  } catch (...) {
    payload = "unknown exception";
  }
  bool ok = writeAll(out, &status, 1) && writeAll(out, payload.data(), payload.size());
  _exit(ok ? 0 : 3);  // no destructors or atexit handlers: they belong to the parent
}

// The line of the child's stderr that says why it ended: a sanitizer's "ERROR:" line, else the last
// (an assertion's text, say).
std::string reasonLine(const std::string& text) {
  size_t at = text.find("ERROR: "), begin, end;
  if (at != std::string::npos) {
    begin = at + 7;
    end = text.find('\n', at);
    end = (end == std::string::npos ? text.size() : end) - 1;
  } else {
    end = text.find_last_not_of("\r\n ");
    if (end == std::string::npos) return "";
    begin = text.find_last_of('\n', end);
    begin = begin == std::string::npos ? 0 : begin + 1;
  }
  std::string line = text.substr(begin, end + 1 - begin);
  return line.size() > 300 ? line.substr(0, 300) + "..." : line;
}

}  // namespace

Expected<std::string> runIsolated(const std::function<Expected<std::string>()>& work, const IsolationLimits& limits) {
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0) return Error{"", "", std::string("pipe: ") + std::strerror(errno)};
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(out[0]), close(out[1]);
    return Error{"", "", std::string("pipe: ") + std::strerror(errno)};
  }
  std::fflush(nullptr);  // what the parent has buffered must not be written twice
  pid_t pid = fork();
  if (pid < 0) {
    for (int fd : {out[0], out[1], err[0], err[1]}) close(fd);
    return Error{"", "", std::string("fork: ") + std::strerror(errno)};
  }
  if (pid == 0) {
    close(out[0]);
    close(err[0]);
    dup2(err[1], STDERR_FILENO);
    runChild(work, limits, out[1]);
  }
  close(out[1]);
  close(err[1]);

  // Both pipes are drained while the child runs (a full pipe would stall it), up to the deadline.
  std::string output, errors;
  bool overflow = false, timedOut = false;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limits.seconds);
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  int open = 2;
  char chunk[65536];
  while (open > 0) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timedOut = true;
      break;
    }
    int n = poll(fds, 2, int(std::min<long long>(left, 1000)));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      ssize_t got = read(fds[i].fd, chunk, sizeof chunk);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open;
        continue;
      }
      std::string& sink = i == 0 ? output : errors;
      if (i == 1 && errors.size() > 65536) errors.erase(0, errors.size() - 32768);  // keep its tail
      sink.append(chunk, size_t(got));
      if (output.size() > limits.maxOutputBytes + 1) {
        overflow = true;
        open = 0;
      }
    }
  }
  if (timedOut || overflow) kill(pid, SIGKILL);
  for (const pollfd& f : fds)
    if (f.fd >= 0) close(f.fd);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }

  if (timedOut) return Error{"", "", "did not finish in " + std::to_string(int(limits.seconds)) + " s (stopped)"};
  if (overflow) return Error{"", "", "gave more than " + std::to_string(limits.maxOutputBytes >> 20) + " MiB (stopped)"};
  std::string why = reasonLine(errors);
  if (WIFSIGNALED(status))
    return Error{"", "", std::string("crashed (") + strsignal(WTERMSIG(status)) + ")" + (why.empty() ? "" : ": " + why)};
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || output.empty())
    return Error{"", "", "failed (exit code " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")" +
                             (why.empty() ? "" : ": " + why)};
  if (output[0] != 'O') return Error{"", "", output.substr(1)};
  return output.substr(1);
}

}  // namespace hybrid
