// Loads the OpenGL 3.3 core functions through the platform's GetProcAddress (OSMesaGetProcAddress,
// glfwGetProcAddress), so riftlab_render runs the same in a window and headless.
#pragma once

#include <string>

#include "base/expected.hpp"

namespace riftlab::render {

using GlProc = void (*)();
using GlGetProcAddress = GlProc (*)(const char* name);

struct GlInfo {
    int version_major = 0;
    int version_minor = 0;
    std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string version;   // GL_VERSION
};

// Call with the context current. Errors: kUnsupported when the loader fails or the context is older than 3.3.
// Thread: the loaded pointers are process-global; load once per context kind before drawing.
Expected<GlInfo> loadGl(GlGetProcAddress get_proc_address);

// Drains glGetError(); returns "" when there was none, else the names of the errors seen (for tests and checks).
std::string glErrors();

}  // namespace riftlab::render
