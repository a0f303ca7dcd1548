// The version `riftlab --version` prints: the project version and the git revision the binary was built from
// ("unknown" when built from a tree without .git). Defined in a file generated at build time
// (cmake/riftlab_version.cmake), linked into the riftlab executable only.
#pragma once

namespace riftlab::app {

extern const char* const kVersion;      // e.g. "0.1.0" (project(VERSION) in CMakeLists.txt)
extern const char* const kGitRevision;  // e.g. "b28426b0c1d2-dirty" or "unknown"

}  // namespace riftlab::app
