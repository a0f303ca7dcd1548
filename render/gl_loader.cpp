#include "render/gl_loader.hpp"

#include "render/gl.hpp"

namespace riftlab::render {

Expected<GlInfo> loadGl(GlGetProcAddress get_proc_address) {
    if (get_proc_address == nullptr) return makeError(ErrorCode::kInvalidArgument, "loadGl: no GetProcAddress given");
    const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(get_proc_address));
    if (version == 0) {
        return makeError(ErrorCode::kUnsupported,
                         "could not load the OpenGL functions (is a GL context current on this thread?)");
    }
    GlInfo info;
    info.version_major = GLAD_VERSION_MAJOR(version);
    info.version_minor = GLAD_VERSION_MINOR(version);
    const auto str = [](GLenum name) {
        const auto* s = reinterpret_cast<const char*>(glGetString(name));
        return std::string(s != nullptr ? s : "?");
    };
    info.renderer = str(GL_RENDERER);
    info.version = str(GL_VERSION);
    if (info.version_major * 10 + info.version_minor < 33) {
        return makeError(ErrorCode::kUnsupported,
                         "OpenGL 3.3 core is needed; the context offers " + info.version + " (" + info.renderer + ")");
    }
    return info;
}

std::string glErrors() {
    std::string out;
    for (int i = 0; i < 16; ++i) {
        const GLenum e = glGetError();
        if (e == GL_NO_ERROR) break;
        if (!out.empty()) out += ", ";
        switch (e) {
            case GL_INVALID_ENUM:
                out += "GL_INVALID_ENUM";
                break;
            case GL_INVALID_VALUE:
                out += "GL_INVALID_VALUE";
                break;
            case GL_INVALID_OPERATION:
                out += "GL_INVALID_OPERATION";
                break;
            case GL_INVALID_FRAMEBUFFER_OPERATION:
                out += "GL_INVALID_FRAMEBUFFER_OPERATION";
                break;
            case GL_OUT_OF_MEMORY:
                out += "GL_OUT_OF_MEMORY";
                break;
            default:
                out += "GL error " + std::to_string(e);
                break;
        }
    }
    return out;
}

}  // namespace riftlab::render
