// Runs a function in a forked child under a memory limit (RLIMIT_AS: the parent's current
// address space plus a budget) and a time limit, and reports how it ended: returned, threw an
// error naming the file, threw something else, crashed, or ran out of time.  A reader that
// crashes, hangs or allocates without bound shows up as kCrash / kTimeout / kOutOfMemory instead
// of taking the test process down.
#pragma once

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <new>
#include <string>

namespace pcl_vote3deep::test {

struct ChildResult {
  enum Kind {
    kReturned,      ///< fn returned
    kError,         ///< fn threw a std::exception (message in `message`)
    kOutOfMemory,   ///< fn threw std::bad_alloc: it tried to allocate beyond the budget
    kUnknownThrow,  ///< fn threw something that is not a std::exception
    kCrash,         ///< killed by a signal (segfault, abort, ...)
    kTimeout,       ///< ran longer than the time limit
  } kind = kCrash;
  int signal = 0;
  std::string message;
};

inline const char* kindName(ChildResult::Kind k) {
  switch (k) {
    case ChildResult::kReturned:
      return "returned";
    case ChildResult::kError:
      return "error";
    case ChildResult::kOutOfMemory:
      return "bad_alloc (unbounded allocation)";
    case ChildResult::kUnknownThrow:
      return "threw a non-std::exception";
    case ChildResult::kCrash:
      return "crashed";
    default:
      return "timed out";
  }
}

/// Current virtual address space of this process in bytes.
inline std::size_t currentAddressSpace() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  statm >> pages;
  return pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

inline ChildResult runInChild(const std::function<void()>& fn, std::size_t memory_budget,
                              unsigned timeout_s) {
  int fds[2];
  ChildResult r;
  if (pipe(fds) != 0) {
    r.message = "pipe failed";
    return r;
  }
  const std::size_t limit = currentAddressSpace() + memory_budget;
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    rlimit rl{limit, limit};
    setrlimit(RLIMIT_AS, &rl);
    alarm(timeout_s);
    int code = 0;
    std::string msg;
    try {
      fn();
    } catch (const std::bad_alloc& e) {
      code = 2;
      msg = e.what();
    } catch (const std::exception& e) {
      code = 1;
      msg = e.what();
    } catch (...) {
      code = 3;
    }
    if (!msg.empty()) {
      const ssize_t ignored = write(fds[1], msg.data(), msg.size());
      (void)ignored;
    }
    close(fds[1]);
    _exit(code);
  }
  close(fds[1]);
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof(buf))) > 0;)
    r.message.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
    r.kind = r.signal == SIGALRM ? ChildResult::kTimeout : ChildResult::kCrash;
  } else {
    const int code = WEXITSTATUS(status);
    r.kind = code == 0   ? ChildResult::kReturned
             : code == 1 ? ChildResult::kError
             : code == 2 ? ChildResult::kOutOfMemory
                         : ChildResult::kUnknownThrow;
  }
  return r;
}

}  // namespace pcl_vote3deep::test
