// The demo's keys, in one table: which keys the windows queue (app/platform/gl_context.hpp's Key), their GLFW codes
// (checked against GLFW's at compile time in app/platform/keys_glfw.cpp), what each does, and the texts that list
// them: `riftlab demo --help` (and so its man page), the tuning UI's "Keys" line and the HUD's key help. What a key
// does is DemoSession::State::handleKeys (app/demo/demo_session.cpp); this table says it for the user.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <string>

namespace riftlab::app {

// The keys the demo acts on. A window queues every press (GLFW's key callback), so a tap shorter than a frame is
// never lost; key repeat is not queued.
enum class Key { kF1, kH, kR, kEscape, kSpace };

struct KeyBinding {
    Key key;
    const char* name;          // as written on the key: "F1", "space"
    int glfw_key;              // GLFW_KEY_* (app/platform/keys_glfw.cpp checks each against GLFW's header)
    const char* action;        // what it does, for --help and the man page
    const char* short_action;  // for the one-line lists (UI, HUD)
};

inline constexpr std::array<KeyBinding, 5> kDemoKeys = {{
    {Key::kF1, "F1", 290, "show or hide the tuning UI (panels and plots)", "UI"},
    {Key::kH, "H", 72, "show or hide the HUD in the headset", "HUD"},
    {Key::kR, "R", 82, "recenter: the current heading becomes forward (not while a text field has the keyboard)",
     "recenter"},
    {Key::kSpace, "space", 32, "pause or play a replay (--replay)", "pause replay"},
    {Key::kEscape, "Esc", 256, "quit", "quit"},
}};

// Every Key has exactly one row (a Key added to the enum without a row fails here).
constexpr bool keyTableComplete() {
    for (int k = 0; k <= static_cast<int>(Key::kSpace); ++k) {
        int rows = 0;
        for (const KeyBinding& b : kDemoKeys) rows += static_cast<int>(b.key) == k ? 1 : 0;
        if (rows != 1) return false;
    }
    return kDemoKeys.size() == static_cast<std::size_t>(Key::kSpace) + 1;
}
static_assert(keyTableComplete(), "app/common/keys.hpp: every Key needs exactly one row in kDemoKeys");

// The Key a GLFW key code stands for; none for keys the demo ignores.
constexpr std::optional<Key> keyForGlfw(int glfw_key) {
    for (const KeyBinding& b : kDemoKeys) {
        if (b.glfw_key == glfw_key) return b.key;
    }
    return std::nullopt;
}

constexpr const KeyBinding& keyBinding(Key key) {
    for (const KeyBinding& b : kDemoKeys) {
        if (b.key == key) return b;
    }
    return kDemoKeys[0];  // unreachable: keyTableComplete()
}

// "Keys: F1 UI, H HUD, R recenter, space pause replay, Esc quit" (the UI's line and the HUD's help).
inline std::string keysLine() {
    std::string s = "Keys:";
    for (std::size_t i = 0; i < kDemoKeys.size(); ++i) {
        s += std::string(i ? ", " : " ") + kDemoKeys[i].name + " " + kDemoKeys[i].short_action;
    }
    return s;
}

// The block at the end of `riftlab demo --help` (help2man makes it the man page's KEYS section).
inline std::string keysHelp() {
    std::string s = "Keys (in either window; every press counts, acted on at the next frame):\n";
    for (const KeyBinding& b : kDemoKeys) {
        std::string name = b.name;
        name.resize(std::max<std::size_t>(name.size(), 8), ' ');
        s += "  " + name + b.action + "\n";
    }
    return s;
}

}  // namespace riftlab::app
