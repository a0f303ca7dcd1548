// The GLFW window behind createGlfwWindow(), for code that needs the GLFWwindow (imgui_impl_glfw, key input).
#pragma once

struct GLFWwindow;

namespace riftlab::app::platform {

class GlContext;

// The GLFWwindow of a context made by createGlfwWindow(); nullptr for any other context (OSMesa).
GLFWwindow* glfwWindowOf(GlContext& context);

}  // namespace riftlab::app::platform
