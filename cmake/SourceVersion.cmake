# Build-time script: writes OUT, a C++ file defining pcl_vote3deep::sourceVersion() as
# `git describe --always --dirty` of the source tree SRC (or "unknown" outside a git checkout) and
# libraryVersion() as VERSION.  The file is rewritten only when its text changes, so a build
# recompiles it only after a commit or a change between clean and dirty.
#   cmake -DSRC=<source dir> -DOUT=<file.cpp> -DVERSION=<x.y.z> -P SourceVersion.cmake
set(describe "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SRC}" describe --always --dirty --abbrev=7
                  OUTPUT_VARIABLE out OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                  RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND NOT out STREQUAL "")
    set(describe "${out}")
  endif()
endif()
set(text "// Generated at build time by cmake/SourceVersion.cmake: do not edit.
#include \"pcl_vote3deep/training/source_version.h\"

namespace pcl_vote3deep {
const char* sourceVersion() { return \"${describe}\"; }
const char* libraryVersion() { return \"${VERSION}\"; }
}  // namespace pcl_vote3deep
")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
