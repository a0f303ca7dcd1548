// Where `riftlab demo` writes its frames (frame_NNNN.png, frames.csv), so that frames of two runs never mix.
// Without --out every run gets a new folder, riftlab-demo/<YYYYmmdd-HHMMSS>-XXXXXX/ (random) here (the checkout's
// .gitignore ignores /riftlab-demo/); with --out DIR the folder is reused, and riftlab's own files from an earlier run
// in it are removed first.
#pragma once

#include <chrono>
#include <string>

#include "base/expected.hpp"

namespace riftlab::app {

inline constexpr const char* kDemoOutParent = "riftlab-demo";
inline constexpr const char* kDemoOutMarker = ".riftlab-demo";  // written into every folder the demo writes to

// "riftlab-demo/<YYYYmmdd-HHMMSS>-XXXXXX" of `now` in local time, XXXXXX random (getrandom) and not existing.
std::string defaultDemoOutDir(std::chrono::system_clock::time_point now = std::chrono::system_clock::now());

// Creates `dir` (and its parents) and marks it as riftlab's. When it already holds frame_NNNN.png files: removes
// them and frames.csv if the folder is riftlab's (the marker, or a frames.csv with the demo's header), else fails
// (kInvalidArgument: the files are someone else's). Returns how many frame files were removed. Errors: kIo.
Expected<int> prepareDemoOutDir(const std::string& dir);

}  // namespace riftlab::app
