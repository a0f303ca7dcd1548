// RAII wrappers for the GL objects riftlab_render uses, and factories that return Expected<> (shader compile and
// link errors carry the file name and the driver's info log; incomplete framebuffers say why). Need a current
// context with the functions loaded (gl_loader.hpp); destroy them while it is still current.
#pragma once

#include <string>
#include <utility>

#include "base/expected.hpp"
#include "render/gl.hpp"

namespace riftlab::render {

namespace detail {
struct BufferDeleter {
    void operator()(GLuint id) const { glDeleteBuffers(1, &id); }
};
struct VertexArrayDeleter {
    void operator()(GLuint id) const { glDeleteVertexArrays(1, &id); }
};
struct TextureDeleter {
    void operator()(GLuint id) const { glDeleteTextures(1, &id); }
};
struct FramebufferDeleter {
    void operator()(GLuint id) const { glDeleteFramebuffers(1, &id); }
};
struct RenderbufferDeleter {
    void operator()(GLuint id) const { glDeleteRenderbuffers(1, &id); }
};
struct ProgramDeleter {
    void operator()(GLuint id) const { glDeleteProgram(id); }
};
}  // namespace detail

// A move-only owner of one GL object name.
template <typename Deleter>
class GlHandle {
public:
    GlHandle() = default;
    explicit GlHandle(GLuint id) : id_(id) {}
    GlHandle(const GlHandle&) = delete;
    GlHandle& operator=(const GlHandle&) = delete;
    GlHandle(GlHandle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
    GlHandle& operator=(GlHandle&& o) noexcept {
        if (this != &o) {
            reset();
            id_ = std::exchange(o.id_, 0);
        }
        return *this;
    }
    ~GlHandle() { reset(); }
    void reset() {
        if (id_ != 0) Deleter{}(id_);
        id_ = 0;
    }
    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }

private:
    GLuint id_ = 0;
};

using GlBuffer = GlHandle<detail::BufferDeleter>;
using GlVertexArray = GlHandle<detail::VertexArrayDeleter>;
using GlTexture = GlHandle<detail::TextureDeleter>;
using GlFramebuffer = GlHandle<detail::FramebufferDeleter>;
using GlRenderbuffer = GlHandle<detail::RenderbufferDeleter>;
using GlProgram = GlHandle<detail::ProgramDeleter>;

GlBuffer makeBuffer();
GlVertexArray makeVertexArray();

// Compiles and links; names are used in error messages (file paths, or "imgui.vert" for built-in sources).
Expected<GlProgram> buildProgram(const std::string& vert_source, const std::string& vert_name,
                                 const std::string& frag_source, const std::string& frag_name);
// Reads dir/vert_file and dir/frag_file and builds them; defines (e.g. "#define TIMEWARP 1\n") go right after each
// file's #version line. Errors: kNotFound (missing file), kParse (compile/link).
Expected<GlProgram> loadProgram(const std::string& dir, const std::string& vert_file, const std::string& frag_file,
                                const std::string& defines = {});

// Uniform location, -1 when the program has none by that name (GL ignores -1).
GLint uniformLocation(const GlProgram& program, const char* name);

// An offscreen colour target (RGBA8 texture, linear filtering, clamped) with an optional 24-bit depth buffer.
struct RenderTarget {
    GlFramebuffer framebuffer;
    GlTexture color;
    GlRenderbuffer depth;
    int width = 0;
    int height = 0;
};
Expected<RenderTarget> makeRenderTarget(int width, int height, bool with_depth);

}  // namespace riftlab::render
