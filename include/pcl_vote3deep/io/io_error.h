// IoError: the exception every reader throws on bad input; it names the file and, for text
// files, the 1-based line.
#pragma once

#include <stdexcept>
#include <string>

namespace pcl_vote3deep {

class IoError : public std::runtime_error {
 public:
  IoError(const std::string& file, const std::string& message, int line = 0)
      : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                           message),
        file_(file),
        line_(line) {}
  const std::string& file() const { return file_; }
  /// 1-based line number, 0 where it does not apply.
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

}  // namespace pcl_vote3deep
