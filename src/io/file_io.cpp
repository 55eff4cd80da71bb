#include "pcl_vote3deep/io/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>

namespace pcl_vote3deep {

namespace {
std::string errnoText(int err) { return err ? std::string(": ") + std::strerror(err) : ""; }
}  // namespace

std::string missingPathReason(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec == std::errc::too_many_symbolic_link_levels) return "is a symbolic link loop";
  if (!ec && fs::exists(status)) return "";
  std::error_code lec;
  if (fs::is_symlink(fs::symlink_status(path, lec)))
    return "is a dangling symbolic link (to " + fs::read_symlink(path, lec).string() + ")";
  return "does not exist";
}

std::uint64_t fileSize(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    const std::string reason = missingPathReason(path);
    throw IoError(path, reason == "does not exist" ? "cannot be opened: file does not exist"
                                                   : "cannot be opened: " + reason);
  }
  if (std::filesystem::is_directory(status)) throw IoError(path, "is a directory, not a file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError(path, "cannot determine the file size: " + ec.message());
  return static_cast<std::uint64_t>(size);
}

std::string readWholeFile(const std::string& path, std::uint64_t max_bytes) {
  const std::uint64_t size = fileSize(path);
  if (size > max_bytes)
    throw IoError(path, "file is " + std::to_string(size) + " bytes, more than the " +
                            std::to_string(max_bytes) + " this reader accepts");
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw IoError(path, "cannot be opened for reading" + errnoText(errno));
  std::string bytes;
  try {
    bytes.resize(static_cast<std::size_t>(size));
  } catch (const std::bad_alloc&) {
    throw IoError(path, "out of memory reading " + std::to_string(size) + " bytes");
  }
  if (size > 0 && std::fread(&bytes[0], 1, bytes.size(), f.get()) != bytes.size())
    throw IoError(path, "read failed (file changed or unreadable)");
  return bytes;
}

std::vector<TextLine> readTextLines(const std::string& path, std::uint64_t max_bytes,
                                    const std::string& what) {
  if (fileSize(path) > max_bytes)
    throw IoError(path, what + " is larger than " + std::to_string(max_bytes) + " bytes");
  const std::string bytes = readWholeFile(path, max_bytes);
  std::vector<TextLine> lines;
  int number = 0;
  // A UTF-8 byte-order mark (Windows editors write one) is not part of the first line.
  const bool bom = bytes.compare(0, 3, "\xEF\xBB\xBF") == 0;
  for (std::size_t begin = bom ? 3 : 0; begin < bytes.size();) {
    std::size_t end = bytes.find('\n', begin);
    if (end == std::string::npos) end = bytes.size();
    ++number;
    std::size_t stop = end;
    if (stop > begin && bytes[stop - 1] == '\r') --stop;
    const std::size_t first = bytes.find_first_not_of(" \t", begin);
    if (first != std::string::npos && first < stop)
      lines.push_back({number, bytes.substr(begin, stop - begin)});
    begin = end + 1;
  }
  return lines;
}

void writeWholeFile(const std::string& path, const std::string& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw IoError(path, "cannot be opened for writing" + errnoText(errno));
  errno = 0;
  const bool written =
      bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool flushed = std::fflush(f) == 0 && !std::ferror(f);
  const int err = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !flushed || !closed)
    throw IoError(path, "write failed" + errnoText(err ? err : errno) + " (" +
                            std::to_string(bytes.size()) + " bytes)");
}

void writeWholeFileAtomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".partial";
  try {
    writeWholeFile(tmp, bytes);
  } catch (...) {
    std::remove(tmp.c_str());  // a full disk must not keep the half-written file
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw IoError(path, "cannot move the finished file into place" + errnoText(err));
  }
}

}  // namespace pcl_vote3deep
