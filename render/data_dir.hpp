// Where riftlab's run-time data (shaders/, assets/) is found. One rule for the build tree and an installed copy:
//   1. $RIFTLAB_DATA_DIR when set (and non-empty): that folder, and only that one;
//   2. otherwise <folder of the running executable>/../share/riftlab: the installed layout (bin/riftlab,
//      share/riftlab/) and the build tree, whose build/share/riftlab/{shaders,assets} are links to the source
//      checkout made at configure time (so edits to shaders/ show up without a rebuild).
// A folder counts only when it holds shaders/scene.vert and assets/scene.txt; otherwise the error names every folder
// tried and what was missing in it, and says how to fix it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace riftlab::render {

struct DataDir {
    std::filesystem::path root;  // holds shaders/ and assets/
    std::string found_by;        // "RIFTLAB_DATA_DIR" or "next to the executable"
    std::filesystem::path shaders() const { return root / "shaders"; }
    std::filesystem::path assets() const { return root / "assets"; }
};

// The rule above with its inputs given: env_value is $RIFTLAB_DATA_DIR (nullptr or "" when unset), exe_path the
// running executable. Errors: kNotFound, naming each folder tried.
Expected<DataDir> locateDataDir(const char* env_value, const std::filesystem::path& exe_path);

// locateDataDir with the real environment and /proc/self/exe. Not cached (cheap: a few stat calls).
Expected<DataDir> findDataDir();

}  // namespace riftlab::render
