// The source version the library was built from, recorded in every trained model's provenance
// (Trainer::provenance) so a model file names the code that made it.  Generated at build time
// (cmake/SourceVersion.cmake).
#pragma once

namespace pcl_vote3deep {

/// `git describe --always --dirty` of the source tree at build time, e.g. "c2f9e6e" or
/// "c2f9e6e-dirty" (uncommitted changes); "unknown" when not built from a git checkout.
const char* sourceVersion();
/// The project's version (CMake's PROJECT_VERSION), e.g. "0.1.0".
const char* libraryVersion();

}  // namespace pcl_vote3deep
