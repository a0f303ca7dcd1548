// The demo's keys come from one table (app/common/keys.hpp): `riftlab demo --help` lists every row, the tuning UI's and
// the HUD's lines are made from it, and the GLFW codes map back to the keys (checked against GLFW at compile time in
// app/platform/keys_glfw.cpp).
#include <catch2/catch.hpp>
#include <sstream>

#include "app/cli/cli.hpp"
#include "app/common/keys.hpp"
#include "app/ui/hud.hpp"

using namespace riftlab::app;

TEST_CASE("riftlab demo --help lists every key of the table the key handling uses", "[app][keys]") {
    CLI::App cli{"riftlab", "riftlab"};
    CommandContext ctx;
    ctx.parse_only = true;
    buildCli(cli, ctx);
    std::ostringstream out, err;
    CHECK(parseAndRun(cli, ctx, {"demo", "--help"}, out, err) == kExitOk);
    const std::string help = out.str();
    CHECK_THAT(help, Catch::Contains(keysHelp()));
    for (const KeyBinding& b : kDemoKeys) {
        CHECK_THAT(help, Catch::Contains(std::string("  ") + b.name) && Catch::Contains(b.action));
        CHECK(keyForGlfw(b.glfw_key) == b.key);
        CHECK(&keyBinding(b.key) == &b);
    }
    CHECK_FALSE(keyForGlfw(65).has_value());  // GLFW_KEY_A: not the demo's
}

TEST_CASE("the UI's Keys line and the HUD's key help come from the same table", "[app][keys]") {
    const std::string line = keysLine();
    CHECK(line == "Keys: F1 UI, H HUD, R recenter, space pause replay, Esc quit");
    riftlab::app::ui::HudFigures f;
    f.predictor = "adaptive";
    const std::vector<std::string> plain = riftlab::app::ui::hudLines(f);
    const std::vector<std::string> with_keys = riftlab::app::ui::hudLines(f, /*show_keys=*/true);
    REQUIRE(with_keys.size() > plain.size());
    std::string joined;
    for (std::size_t i = plain.size(); i < with_keys.size(); ++i) joined += with_keys[i] + " ";
    for (const KeyBinding& b : kDemoKeys)
        CHECK_THAT(joined, Catch::Contains(std::string(b.name) + " " + b.short_action));
}
