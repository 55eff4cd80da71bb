// app_common.h: the conventions every vote3deep_* app and benchmark follows.
// Part of the apps' common library (apps/common); they include it as "app_common.h".
//
// * One top-level runner:
//       int main(int argc, char** argv) {
//         return pcl_vote3deep::app::runApp("vote3deep_x", argc, argv, body);
//       }
//   body(argc, argv) parses options, calls the library and returns an exit code.  runApp catches
//   everything that escapes it and prints ONE line on stderr, "APP: error: ..." (or
//   "APP: usage error: ...", followed by the usage text given to setUsage()).
// * Exit codes (docs/reliability.md):
//       0  kExitSuccess          success
//       1  kExitError            error: a bad input file (the message names it, and the line for
//                                text files) or a runtime failure (write failed, out of memory)
//       2  kExitUsage            usage error: bad, missing or out-of-range option or value
//                                (boost::program_options errors, UsageError)
//       3  kExitSomeInputsFailed a batch finished, but some inputs were bad: each was named,
//                                skipped, and the count is printed at the end (BatchFailures)
// * What is caught: UsageError and boost::program_options::error -> 2; IoError (already names
//   file and line) -> 1; any other std::exception -> 1, prefixed with the input being processed
//   (InputScope) when there is one; std::bad_alloc -> 1, "FILE: out of memory"; anything else -> 1.
// * Options: parseInteger / parseReal / parseIntList / parseRealList turn option text into numbers
// and throw
//   UsageError naming the option for anything else ("-1" for an unsigned, "1,abc", 1e400, ...).
//   Read unsigned options as std::string and convert with parseInteger: Boost's lexical_cast
//   takes "-1" as 2^64-1.
// * InputScope scope("path or --option value"): names what is being processed for messages of
//   exceptions that do not name it themselves (JSON errors, std::bad_alloc, ...).
// * Progress: progressLine(text) rewrites one "\r" status line on stderr (not a terminal: a line
//   every 30 s); every error, warning and endProgressLine() first ends it, so a message never
//   lands glued to a progress line.
// * Batches: BatchFailures::fail(file, message) prints "APP: error: FILE: message (skipped)"
//   and counts; BatchFailures::finish(total) prints "APP: N of M inputs failed" and returns 3
//   (or 0 when nothing failed).  Library code never prints: it throws, the app decides.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <new>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep {
namespace app {

enum ExitCode : int {
  kExitSuccess = 0,
  kExitError = 1,
  kExitUsage = 2,
  kExitSomeInputsFailed = 3,
};

/// A bad, missing or out-of-range option or value: exit status 2.  The message names the option.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
struct AppState {
  std::string name = "vote3deep";
  std::string usage;
  std::vector<std::string> inputs;  // InputScope stack
  std::string unwound_input;        // innermost scope an exception left through
  bool progress_open = false;
  std::size_t progress_width = 0;
  int progress_tty = -1;  // stderr a terminal? (-1: not asked yet)
  std::optional<std::chrono::steady_clock::time_point> progress_last;  // not a terminal: last line
};
inline AppState& state() {
  static AppState s;
  return s;
}
inline bool startsWith(const std::string& s, const std::string& prefix) {
  return !prefix.empty() && s.compare(0, prefix.size(), prefix) == 0;
}
}  // namespace detail

inline const std::string& appName() { return detail::state().name; }
/// Usage text printed after a usage error (typically the options description).
inline void setUsage(const std::string& text) { detail::state().usage = text; }

/// Names the file or option being processed while it is alive (nested scopes stack).
/// An exception that leaves the scope remembers it, so runApp's handler (which runs after the
/// scope is gone) can still name the input.
class InputScope {
 public:
  explicit InputScope(const std::string& what) : exceptions_(std::uncaught_exceptions()) {
    detail::state().inputs.push_back(what);
    detail::state().unwound_input.clear();
  }
  ~InputScope() {
    auto& st = detail::state();
    if (std::uncaught_exceptions() > exceptions_ && st.unwound_input.empty())
      st.unwound_input = st.inputs.back();
    st.inputs.pop_back();
  }
  InputScope(const InputScope&) = delete;
  InputScope& operator=(const InputScope&) = delete;

 private:
  int exceptions_;
};
/// The innermost live InputScope's text, else the one the last exception left, else "".
inline std::string currentInput() {
  const auto& st = detail::state();
  return st.inputs.empty() ? st.unwound_input : st.inputs.back();
}

// ---- progress line and messages ------------------------------------------------------------

/// How often progressLine writes when stderr is not a terminal (a log file or a pipe).
constexpr double kProgressLogSeconds = 30.0;

/// Rewrites the one-line progress status on stderr ("\r" + text).  When stderr is not a
/// terminal, "\r" rewrites would pile up in the log: the status is written as a line of its own,
/// at most every kProgressLogSeconds.
inline void progressLine(const std::string& text) {
  auto& st = detail::state();
  if (st.progress_tty < 0) st.progress_tty = isatty(fileno(stderr)) ? 1 : 0;
  if (st.progress_tty == 0) {
    const auto now = std::chrono::steady_clock::now();
    if (st.progress_last &&
        std::chrono::duration<double>(now - *st.progress_last).count() < kProgressLogSeconds)
      return;
    std::fprintf(stderr, "%s\n", text.c_str());
    std::fflush(stderr);
    st.progress_last = now;
    return;
  }
  // Pad with blanks so a shorter line fully covers the previous one.
  const std::size_t pad = st.progress_width > text.size() ? st.progress_width - text.size() : 0;
  std::fprintf(stderr, "\r%s%s", text.c_str(), std::string(pad, ' ').c_str());
  std::fflush(stderr);
  st.progress_open = true;
  st.progress_width = text.size();
}
/// Ends the progress line (newline) if one is open; safe to call any time.
inline void endProgressLine() {
  if (detail::state().progress_open) {
    std::fputc('\n', stderr);
    std::fflush(stderr);
    detail::state().progress_open = false;
    detail::state().progress_width = 0;
  }
}
/// "APP: error: message" on stderr, on its own line.
inline void printError(const std::string& message) {
  endProgressLine();
  std::fprintf(stderr, "%s: error: %s\n", appName().c_str(), message.c_str());
  std::fflush(stderr);
}
/// "APP: warning: message" on stderr, on its own line.
inline void printWarning(const std::string& message) {
  endProgressLine();
  std::fprintf(stderr, "%s: warning: %s\n", appName().c_str(), message.c_str());
  std::fflush(stderr);
}

/// "APP: warning: WHAT is deprecated, use USE (...)": an old option spelling still accepted
/// for one release (docs/apps.md).
inline void warnDeprecated(const std::string& what, const std::string& use) {
  printWarning(what + " is deprecated, use " + use +
               " (the old spelling is removed in the next release)");
}

/// The message for an exception: IoError as it is (it names file and line); others prefixed
/// with `input` (or the current InputScope) unless they already start with it.
inline std::string describeException(const std::exception& e, std::string input = std::string()) {
  if (input.empty()) input = currentInput();
  if (dynamic_cast<const IoError*>(&e)) return e.what();
  std::string what = e.what();
  if (dynamic_cast<const std::bad_alloc*>(&e)) what = "out of memory (std::bad_alloc)";
  if (input.empty() || detail::startsWith(what, input)) return what;
  return input + ": " + what;
}

// ---- batches -------------------------------------------------------------------------------

/// Counts the inputs of a batch that failed; each is named and skipped, the batch goes on.
class BatchFailures {
 public:
  /// Prints "APP: error: FILE: message (skipped)" (FILE omitted if message starts with it).
  void fail(const std::string& file, const std::string& message) {
    ++count_;
    detail::state().unwound_input.clear();
    printError(
        (file.empty() || detail::startsWith(message, file) ? message : file + ": " + message) +
        " (skipped)");
  }
  void fail(const std::string& file, const std::exception& e) {
    fail(file, describeException(e, file));
  }
  std::size_t count() const { return count_; }
  /// Ends the batch: prints "APP: N of TOTAL inputs failed (named above)" when some did and
  /// returns kExitSomeInputsFailed, else kExitSuccess.
  int finish(std::size_t total, const char* what = "inputs") const {
    if (count_ == 0) return kExitSuccess;
    endProgressLine();
    std::fprintf(stderr, "%s: %zu of %zu %s failed (named above, skipped)\n", appName().c_str(),
                 count_, total, what);
    return kExitSomeInputsFailed;
  }

 private:
  std::size_t count_ = 0;
};

// ---- option values -------------------------------------------------------------------------

/// Integer option value in [lo, hi]; anything else (sign for unsigned, junk, overflow) throws
/// UsageError naming the option.
template <class T>
T parseInteger(const std::string& option, const std::string& text,
               T lo = std::numeric_limits<T>::lowest(), T hi = std::numeric_limits<T>::max()) {
  static_assert(std::is_integral<T>::value, "parseInteger needs an integer type");
  const auto bad = [&](const std::string& why) {
    return UsageError(option + " '" + text + "' " + why);
  };
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) throw bad("is not an integer");
  const char* s = text.c_str() + first;
  char* end = nullptr;
  errno = 0;
  if (std::is_unsigned<T>::value) {
    if (*s == '-') throw bad("must not be negative");
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (end == s || *end != '\0') throw bad("is not an integer");
    if (errno == ERANGE || v > static_cast<unsigned long long>(hi) ||
        v < static_cast<unsigned long long>(lo))
      throw bad("is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<T>(v);
  }
  const long long v = std::strtoll(s, &end, 10);
  if (end == s || *end != '\0') throw bad("is not an integer");
  if (errno == ERANGE || v > static_cast<long long>(hi) || v < static_cast<long long>(lo))
    throw bad("is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<T>(v);
}

/// Finite real option value in [lo, hi]; throws UsageError naming the option.
inline double parseReal(const std::string& option, const std::string& text,
                        double lo = std::numeric_limits<double>::lowest(),
                        double hi = std::numeric_limits<double>::max()) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0') throw UsageError(option + " '" + text + "' is not a number");
  if (errno == ERANGE || !std::isfinite(v))
    throw UsageError(option + " '" + text + "' is not a finite number in range");
  if (v < lo || v > hi)
    throw UsageError(option + " '" + text + "' is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v;
}

namespace detail {
/// Splits a comma-separated list and converts every item with parse(item); at least one item,
/// none empty.
template <typename T, typename Parse>
std::vector<T> parseList(const std::string& option, const std::string& text, Parse parse) {
  std::vector<T> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty())
      throw UsageError(option + " '" + text + "': empty item in a comma-separated list");
    out.push_back(parse(item));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}
}  // namespace detail

/// Comma-separated integers ("1,2"), each in [lo, hi]; at least one.
inline std::vector<int> parseIntList(const std::string& option, const std::string& text,
                                     int lo = std::numeric_limits<int>::lowest(),
                                     int hi = std::numeric_limits<int>::max()) {
  return detail::parseList<int>(option, text, [&](const std::string& item) {
    return parseInteger<int>(option, item, lo, hi);
  });
}

/// Comma-separated real numbers ("-80,1.5"); at least one.
inline std::vector<double> parseRealList(const std::string& option, const std::string& text) {
  return detail::parseList<double>(
      option, text, [&](const std::string& item) { return parseReal(option, item); });
}

/// --crop's one syntax in every app: "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX" (sensor frame, metres;
/// written --crop=... so a leading minus is not read as an option).  Returns the six numbers;
/// throws UsageError naming the option for another count or a minimum not below its maximum.
inline std::vector<double> parseCrop(const std::string& option, const std::string& text) {
  const std::vector<double> c = parseRealList(option, text);
  if (c.size() != 6)
    throw UsageError(option + " '" + text + "' is not XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX");
  for (int a = 0; a < 3; ++a)
    if (!(c[a] < c[a + 3]))
      throw UsageError(option + " '" + text +
                       "': each minimum must be below its maximum (a zero or negative volume "
                       "holds no points)");
  return c;
}

/// Comma-separated names ("Car,Cyclist"); at least one, none empty.
inline std::vector<std::string> parseNameList(const std::string& option, const std::string& text) {
  return detail::parseList<std::string>(option, text, [](const std::string& item) { return item; });
}

/// The inverse of parseNameList: names joined by commas.
inline std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

/// Checks that every name of a class list option is one of `known` (the loaded models' classes,
/// case-sensitive as in the label files); throws UsageError naming the option and the value.
inline void checkClassNames(const std::string& option, const std::vector<std::string>& names,
                            const std::set<std::string>& known) {
  for (const std::string& n : names)
    if (!known.count(n)) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw UsageError(option + " '" + n + "': no such class among the models (" + list + ")");
    }
}

/// --refine-heading's and --refine-centre's text: class names, or "none" for no class.  With
/// `known` (the user gave the option), every name must be one of the loaded models' classes.
inline std::vector<std::string> parseRefinedClasses(const std::string& option,
                                                    const std::string& text,
                                                    const std::set<std::string>* known = nullptr) {
  const std::vector<std::string> names =
      text == "none" ? std::vector<std::string>() : parseNameList(option, text);
  if (known) checkClassNames(option, names, *known);
  return names;
}

/// --threads: 0 (all cores) up to 4 threads a core.  More threads than cores gain nothing, and
/// thousands of them exhaust memory inside the OpenMP runtime, which then aborts the process
/// with its own message instead of an error.
inline int parseThreads(const std::string& option, const std::string& text) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  try {
    return parseInteger<int>(option, text, 0, 4 * cores);
  } catch (const UsageError& e) {
    throw UsageError(std::string(e.what()) + " (this machine has " + std::to_string(cores) +
                     " cores; at most 4 threads a core)");
  }
}

/// Throws UsageError if `output` (an option's file) is one of `inputs` (files or folders): a
/// careless --stats naming a cloud would overwrite it.
inline void refuseOutputOverInput(const std::string& option, const std::string& output,
                                  const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(output, ec);
  if (ec) return;
  for (const std::string& in : inputs) {
    std::error_code iec;
    if (fs::weakly_canonical(in, iec) == out && !iec)
      throw UsageError(option + " '" + output + "' is an input (" + in +
                       "): it would be overwritten");
  }
}

// ---- command line --------------------------------------------------------------------------

/// An option's old spelling (docs/apps.md), still accepted for one release: the argument is
/// rewritten to the new spelling and a deprecation warning names both.
struct DeprecatedSpelling {
  std::string old_spelling;  ///< as typed: "--out", "-c", "--gt"
  /// What it becomes: an option ("--output"), or "" when its value is now a positional
  /// argument (e.g. "--results DIR" -> "DIR").
  std::string new_spelling;
  /// The warning's "use ..." text (default: new_spelling).
  std::string advice = std::string();
};

namespace detail {
/// True for a number with a leading minus ("-1.5", "-40", "-1e3"), which Boost would take for a
/// short option.
inline bool isNegativeNumber(const std::string& s) {
  if (s.size() < 2 || s[0] != '-') return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}
inline bool isNumber(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}
}  // namespace detail

/// The arguments after argv[0], in the apps' one convention (docs/apps.md):
/// * every old spelling in `deprecated` becomes its new one (one warning each);
/// * "--crop X Y Z X Y Z" (six numbers, the old vote3deep_features form) becomes
///   "--crop=X,Y,Z,X,Y,Z" (warning);
/// * "--option -1.5" becomes "--option=-1.5" when --option takes a value, so negative numbers
///   are values, not short options.
inline std::vector<std::string> normalizeArguments(
    int argc, char** argv, const boost::program_options::options_description& opts,
    const std::vector<DeprecatedSpelling>& deprecated) {
  std::vector<std::string> out;
  const auto takesValue = [&](const std::string& long_name) {
    const auto* d = opts.find_nothrow(long_name, false);
    return d && d->semantic()->max_tokens() > 0;
  };
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") {
      for (; i < argc; ++i) out.push_back(argv[i]);
      break;
    }
    std::string name = arg, value;
    bool has_value = false;
    if (detail::startsWith(arg, "--")) {
      const std::size_t eq = arg.find('=');
      if (eq != std::string::npos) {
        name = arg.substr(0, eq);
        value = arg.substr(eq + 1);
        has_value = true;
      }
    }
    for (const DeprecatedSpelling& d : deprecated) {
      if (name != d.old_spelling) continue;
      warnDeprecated(d.old_spelling, !d.advice.empty()        ? d.advice
                                     : d.new_spelling.empty() ? "a positional argument"
                                                              : d.new_spelling);
      if (d.new_spelling.empty()) {  // the value is positional now
        if (has_value)
          out.push_back(value);
        else if (i + 1 < argc)
          out.push_back(argv[++i]);
        name.clear();
      } else {
        name = d.new_spelling;
      }
      break;
    }
    if (name.empty()) continue;
    if (name == "--crop" && !has_value && i + 6 < argc) {
      bool six = true;
      for (int k = 1; k <= 6; ++k) six = six && detail::isNumber(argv[i + k]);
      if (six) {
        std::string joined;
        for (int k = 1; k <= 6; ++k) joined += std::string(k > 1 ? "," : "") + argv[i + k];
        warnDeprecated("--crop with six separate numbers", "--crop=" + joined);
        out.push_back("--crop=" + joined);
        i += 6;
        continue;
      }
    }
    if (has_value) {
      out.push_back(name + "=" + value);
    } else if (detail::startsWith(name, "--") && i + 1 < argc &&
               detail::isNegativeNumber(argv[i + 1]) && takesValue(name.substr(2))) {
      out.push_back(name + "=" + argv[++i]);
    } else {
      out.push_back(name);
    }
  }
  return out;
}

/// Parses argv against opts (and positional arguments pos), records the options text as the
/// usage shown after a usage error, and prints it for -h/--help.  No arguments at all is a
/// usage error (the usage is printed, exit 2).  Old spellings in `deprecated` still work, with
/// a warning (normalizeArguments).  Returns false when --help was given (the app then exits 0);
/// Boost's parse errors propagate (runApp: exit 2).
inline bool parseCommandLine(int argc, char** argv,
                             const boost::program_options::options_description& opts,
                             const boost::program_options::positional_options_description& pos,
                             boost::program_options::variables_map& vm,
                             const std::vector<DeprecatedSpelling>& deprecated = {}) {
  namespace po = boost::program_options;
  std::ostringstream usage;
  usage << opts;
  setUsage(usage.str());
  if (argc <= 1) throw UsageError("no arguments given");
  po::store(po::command_line_parser(normalizeArguments(argc, argv, opts, deprecated))
                .options(opts)
                .positional(pos)
                .run(),
            vm);
  if (vm.count("help")) {
    std::printf("%s\n", usage.str().c_str());
    return false;
  }
  po::notify(vm);
  return true;
}

// ---- the runner ----------------------------------------------------------------------------

/// Runs body(argc, argv) and turns whatever escapes it into one message and an exit code.
inline int runApp(const char* app_name, int argc, char** argv,
                  const std::function<int(int, char**)>& body) {
  detail::state().name = app_name;
  const auto usage = [&](const std::string& what) {
    endProgressLine();
    std::fprintf(stderr, "%s: usage error: %s\n", app_name, what.c_str());
    if (!detail::state().usage.empty())
      std::fprintf(stderr, "%s\n", detail::state().usage.c_str());
    else
      std::fprintf(stderr, "(see %s --help)\n", app_name);
    return static_cast<int>(kExitUsage);
  };
  try {
    const int rc = body(argc, argv);
    endProgressLine();
    return rc;
  } catch (const UsageError& e) {
    return usage(e.what());
  } catch (const boost::program_options::error& e) {
    return usage(e.what());
  } catch (const std::bad_alloc& e) {
    printError(describeException(e));
  } catch (const std::exception& e) {
    printError(describeException(e));
  } catch (...) {
    printError(currentInput().empty() ? std::string("unknown exception")
                                      : currentInput() + ": unknown exception");
  }
  return kExitError;
}

/// The command line as a shell would re-run it: arguments joined by spaces, each one with
/// characters outside [A-Za-z0-9_./:=,+-] single-quoted (for provenance records).
inline std::string commandLine(int argc, char** argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghij"
                                         "klmnopqrstuvwxyz0123456789_./:=,+-") == std::string::npos;
    if (i > 0) out += ' ';
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (const char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

}  // namespace app
}  // namespace pcl_vote3deep
