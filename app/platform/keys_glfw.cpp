// app/common/keys.hpp names the GLFW key code of every key the demo acts on without including GLFW (the UI and the
// command line read the table too); here each code is checked against GLFW's header, and the window's key callback can
// map a GLFW key through keyForGlfw().
#include <GLFW/glfw3.h>

#include "app/common/keys.hpp"

namespace riftlab::app {

static_assert(keyBinding(Key::kF1).glfw_key == GLFW_KEY_F1);
static_assert(keyBinding(Key::kH).glfw_key == GLFW_KEY_H);
static_assert(keyBinding(Key::kR).glfw_key == GLFW_KEY_R);
static_assert(keyBinding(Key::kEscape).glfw_key == GLFW_KEY_ESCAPE);
static_assert(keyBinding(Key::kSpace).glfw_key == GLFW_KEY_SPACE);
static_assert(keyForGlfw(GLFW_KEY_F1) == Key::kF1 && keyForGlfw(GLFW_KEY_ESCAPE) == Key::kEscape);
static_assert(!keyForGlfw(GLFW_KEY_A).has_value());

}  // namespace riftlab::app
