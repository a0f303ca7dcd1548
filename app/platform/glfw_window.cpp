// Windowed GL through GLFW 3.3 (X11/GLX). GLFW 3.3 has no null platform, so headless runs use OSMesa instead.
#include "app/platform/glfw_window.hpp"

#include "app/platform/gl_context.hpp"

#ifdef RIFTLAB_HAVE_GLFW
#include <GLFW/glfw3.h>
#endif

#include <string>

namespace riftlab::app::platform {

#ifdef RIFTLAB_HAVE_GLFW
namespace {

std::string g_last_glfw_error;

void onGlfwError(int code, const char* description) {
    g_last_glfw_error = "GLFW error " + std::to_string(code) + ": " + (description ? description : "?");
}

class GlfwContext final : public GlContext {
public:
    explicit GlfwContext(GLFWwindow* window) : window_(window) {}
    ~GlfwContext() override {
        glfwDestroyWindow(window_);
        glfwTerminate();
    }
    GlfwContext(const GlfwContext&) = delete;
    GlfwContext& operator=(const GlfwContext&) = delete;
    void setInfo(const render::GlInfo& info) { gl_info_ = info; }
    bool headless() const override { return false; }
    int width() const override {
        int w = 0, h = 0;
        glfwGetFramebufferSize(window_, &w, &h);
        return w;
    }
    int height() const override {
        int w = 0, h = 0;
        glfwGetFramebufferSize(window_, &w, &h);
        return h;
    }
    void present() override { glfwSwapBuffers(window_); }
    bool poll() override {
        glfwPollEvents();
        return glfwWindowShouldClose(window_) == 0;
    }
    GLFWwindow* window() const { return window_; }

private:
    GLFWwindow* window_;
};

}  // namespace

Expected<std::unique_ptr<GlContext>> createGlfwWindow(int width, int height, const std::string& title) {
    glfwSetErrorCallback(onGlfwError);
    if (glfwInit() != GLFW_TRUE) {
        return makeError(ErrorCode::kUnsupported, "cannot open a window (no display?): " + g_last_glfw_error +
                                                      "; use --headless");
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    GLFWwindow* window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (window == nullptr) {
        glfwTerminate();
        return makeError(ErrorCode::kUnsupported, "cannot create an OpenGL 3.3 core window: " + g_last_glfw_error);
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(1);
    auto context = std::make_unique<GlfwContext>(window);
    auto info = render::loadGl(reinterpret_cast<render::GlGetProcAddress>(&glfwGetProcAddress));
    if (!info) return info.error();
    context->setInfo(*info);
    return std::unique_ptr<GlContext>(std::move(context));
}

GLFWwindow* glfwWindowOf(GlContext& context) {
    auto* glfw = dynamic_cast<GlfwContext*>(&context);
    return glfw != nullptr ? glfw->window() : nullptr;
}

#else

Expected<std::unique_ptr<GlContext>> createGlfwWindow(int, int, const std::string&) {
    return makeError(ErrorCode::kUnsupported, "riftlab was built without GLFW (RIFTLAB_WITH_GLFW=OFF); use --headless");
}

GLFWwindow* glfwWindowOf(GlContext&) { return nullptr; }

#endif

}  // namespace riftlab::app::platform
