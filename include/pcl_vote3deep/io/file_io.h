// Whole-file reads and writes with every failure reported: reads bounded by a maximum size (a
// hostile or mistaken file cannot make a reader allocate without limit), writes checked after the
// file is flushed and closed (a full disk or /dev/full is an error, not a short file).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep {

/// Why path cannot be used, as a phrase after the path: "is a symbolic link loop", "is a
/// dangling symbolic link (to TARGET)" or "does not exist"; "" if it exists.
std::string missingPathReason(const std::string& path);

/// Size of a regular file in bytes.  Throws IoError if it is missing, a directory or unreadable.
std::uint64_t fileSize(const std::string& path);

/// Reads the whole file.  Throws IoError if it is missing or unreadable, larger than max_bytes,
/// or if memory for it cannot be allocated.
std::string readWholeFile(const std::string& path, std::uint64_t max_bytes);

/// One line of a text file: its 1-based number and its text without the line break.
struct TextLine {
  int number = 0;
  std::string text;
};

/// Reads a text file of at most max_bytes (what names the kind of file in the errors, e.g.
/// "label file") and returns its lines that hold more than spaces and tabs, without their "\n" or
/// "\r\n" and without a leading UTF-8 byte-order mark.  Throws IoError if the file is missing,
/// unreadable or larger than max_bytes.
std::vector<TextLine> readTextLines(const std::string& path, std::uint64_t max_bytes,
                                    const std::string& what);

/// Writes bytes to path (created or truncated).  Throws IoError if the file cannot be opened or
/// if writing, flushing or closing it fails.
void writeWholeFile(const std::string& path, const std::string& bytes);

/// Writes bytes to path + ".partial", then renames it to path (atomic within a file system): a
/// reader never sees a half-written file; a failed write (a full disk) removes its ".partial",
/// an interrupted one leaves at most a ".partial".
/// Throws IoError like writeWholeFile, or if the rename fails.
void writeWholeFileAtomic(const std::string& path, const std::string& bytes);

}  // namespace pcl_vote3deep
