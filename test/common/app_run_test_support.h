// Shared by the app tests: run a command line and check its exit status and output, or run an
// app with its output to a log file.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace pcl_vote3deep {
namespace test {

struct AppRun {
  int code = -1;
  std::string out;
};

/// Runs a shell command line (stdout and stderr together); code is the exit status, or 128 +
/// signal if it was killed.
inline AppRun run(const std::string& cmd) {
  AppRun r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof(buf), p)) > 0;) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

/// Runs `app` (quoted) with `args`, stdout and stderr to `log`; the exit status, -1 if it did
/// not exit.
inline int runToLog(const std::string& app, const std::string& args,
                    const std::filesystem::path& log) {
  const std::string cmd = "\"" + app + "\" " + args + " > \"" + log.string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

inline bool contains(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

}  // namespace test
}  // namespace pcl_vote3deep

// Runs (evaluates) the command once, then checks its exit status and that its output holds
// every needle.
#define EXPECT_RUN(command_run, expected_code, ...)                \
  do {                                                             \
    const ::pcl_vote3deep::test::AppRun r_ = (command_run);        \
    EXPECT_EQ(r_.code, expected_code) << r_.out;                   \
    for (const char* needle : {"", __VA_ARGS__})                   \
      EXPECT_TRUE(::pcl_vote3deep::test::contains(r_.out, needle)) \
          << "output lacks '" << needle << "':\n"                  \
          << r_.out;                                               \
  } while (0)
