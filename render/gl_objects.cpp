#include "render/gl_objects.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

#include "render/text_file.hpp"

namespace riftlab::render {

namespace {

std::string shaderLog(GLuint shader) {
    GLint len = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<size_t>(len > 1 ? len : 1), '\0');
    glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return std::string(log.data());
}

std::string programLog(GLuint program) {
    GLint len = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<size_t>(len > 1 ? len : 1), '\0');
    glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return std::string(log.data());
}

Expected<GLuint> compile(GLenum type, const std::string& source, const std::string& name) {
    const GLuint shader = glCreateShader(type);
    const char* src = source.c_str();
    glShaderSource(shader, 1, &src, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        const std::string log = shaderLog(shader);
        glDeleteShader(shader);
        return makeError(ErrorCode::kParse, name + ": shader compile failed:\n" + log);
    }
    return shader;
}

Expected<std::string> readText(const std::string& path) {
    return readTextInput(path, "shader file (check --shader-dir)");
}

}  // namespace

GlBuffer makeBuffer() {
    GLuint id = 0;
    glGenBuffers(1, &id);
    return GlBuffer(id);
}

GlVertexArray makeVertexArray() {
    GLuint id = 0;
    glGenVertexArrays(1, &id);
    return GlVertexArray(id);
}

Expected<GlProgram> buildProgram(const std::string& vert_source, const std::string& vert_name,
                                 const std::string& frag_source, const std::string& frag_name) {
    auto vs = compile(GL_VERTEX_SHADER, vert_source, vert_name);
    if (!vs) return vs.error();
    auto fs = compile(GL_FRAGMENT_SHADER, frag_source, frag_name);
    if (!fs) {
        glDeleteShader(*vs);
        return fs.error();
    }
    GlProgram program(glCreateProgram());
    glAttachShader(program.id(), *vs);
    glAttachShader(program.id(), *fs);
    glLinkProgram(program.id());
    glDeleteShader(*vs);
    glDeleteShader(*fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        return makeError(ErrorCode::kParse,
                         vert_name + " + " + frag_name + ": program link failed:\n" + programLog(program.id()));
    }
    return program;
}

Expected<GlProgram> loadProgram(const std::string& dir, const std::string& vert_file, const std::string& frag_file,
                                const std::string& defines) {
    const std::string vp = dir + "/" + vert_file, fp = dir + "/" + frag_file;
    auto vsrc = readText(vp);
    if (!vsrc) return vsrc.error();
    auto fsrc = readText(fp);
    if (!fsrc) return fsrc.error();
    if (defines.empty()) return buildProgram(*vsrc, vp, *fsrc, fp);
    // After the #version line, then #line so the driver's log keeps the file's own line numbers.
    const auto withDefines = [&defines](const std::string& src) {
        const size_t v = src.find("#version");
        const size_t eol = v == std::string::npos ? std::string::npos : src.find('\n', v);
        if (eol == std::string::npos) return defines + src;
        const int next_line = 2 + static_cast<int>(std::count(src.begin(), src.begin() + static_cast<long>(eol), '\n'));
        return src.substr(0, eol + 1) + defines + "#line " + std::to_string(next_line) + "\n" + src.substr(eol + 1);
    };
    return buildProgram(withDefines(*vsrc), vp + " [" + defines.substr(0, defines.find('\n')) + "]", withDefines(*fsrc),
                        fp + " [" + defines.substr(0, defines.find('\n')) + "]");
}

GLint uniformLocation(const GlProgram& program, const char* name) { return glGetUniformLocation(program.id(), name); }

Expected<RenderTarget> makeRenderTarget(int width, int height, bool with_depth) {
    if (width <= 0 || height <= 0) {
        return makeError(ErrorCode::kInvalidArgument, "render target size must be positive, got " +
                                                          std::to_string(width) + "x" + std::to_string(height));
    }
    // Over the implementation's limits the framebuffer is only 'incomplete': say which limit, in pixels.
    GLint max_texture = 0, max_renderbuffer = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
    const GLint max_side = with_depth ? std::min(max_texture, max_renderbuffer) : max_texture;
    if (max_side > 0 && std::max(width, height) > max_side) {
        return makeError(ErrorCode::kUnsupported, "a render target of " + std::to_string(width) + "x" +
                                                      std::to_string(height) + " px is over this OpenGL's largest of " +
                                                      std::to_string(max_side) + "x" + std::to_string(max_side) +
                                                      " (GL_MAX_TEXTURE_SIZE" +
                                                      (with_depth ? ", GL_MAX_RENDERBUFFER_SIZE" : "") +
                                                      "): lower the render scale or the output size");
    }
    for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
    }  // earlier errors cleared, so an out-of-memory below is this target's
    RenderTarget t;
    t.width = width;
    t.height = height;
    GLuint id = 0;
    glGenTextures(1, &id);
    t.color = GlTexture(id);
    glBindTexture(GL_TEXTURE_2D, id);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);

    glGenFramebuffers(1, &id);
    t.framebuffer = GlFramebuffer(id);
    glBindFramebuffer(GL_FRAMEBUFFER, id);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.color.id(), 0);
    if (with_depth) {
        glGenRenderbuffers(1, &id);
        t.depth = GlRenderbuffer(id);
        glBindRenderbuffer(GL_RENDERBUFFER, id);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
        glBindRenderbuffer(GL_RENDERBUFFER, 0);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, id);
    }
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (glGetError() == GL_OUT_OF_MEMORY) {
        return makeError(ErrorCode::kUnsupported, "not enough memory for a render target of " + std::to_string(width) +
                                                      "x" + std::to_string(height) +
                                                      " px: lower the render scale or the output size");
    }
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        return makeError(
            ErrorCode::kUnsupported, "framebuffer " + std::to_string(width) + "x" + std::to_string(height) +
                                         " incomplete (status 0x" +
                                         [&] {
                                             std::ostringstream s;
                                             s << std::hex << status;
                                             return s.str();
                                         }() +
                                         ")");
    }
    return t;
}

}  // namespace riftlab::render
