// SceneDescriptionTest: the scene file parses, errors name the line, the mesh stays cheap and inside the room.
#include <catch2/catch.hpp>

#include <fstream>
#include <limits>
#include <sstream>

#include <glm/common.hpp>

#include "render/scene_description.hpp"

using namespace riftlab::render;

namespace {
std::string readAsset() {
    std::ifstream in(std::string(RIFTLAB_SOURCE_DIR) + "/assets/scene.txt");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}
}  // namespace

TEST_CASE("The shipped scene parses and builds a cheap mesh inside the room", "[render][scene]") {
    const std::string text = readAsset();
    REQUIRE_FALSE(text.empty());
    auto scene = parseSceneDescription(text, "assets/scene.txt");
    REQUIRE(scene.ok());
    CHECK(scene->walls.size() == 4);
    CHECK(scene->cubes.size() >= 5);
    CHECK(scene->cross_distance_m == 2.0f);
    const auto tris = buildSceneTriangles(*scene);
    REQUIRE(tris.size() % 3 == 0);
    // llvmpipe is CPU-bound: a few hundred to a couple of thousand triangles.
    CHECK(tris.size() / 3 > 100);
    CHECK(tris.size() / 3 < 3000);
    for (const auto& v : tris) {
        CHECK(std::abs(v.position_world.x) <= scene->room_half_size_m + 1e-4f);
        CHECK(std::abs(v.position_world.z) <= scene->room_half_size_m + 1e-4f);
        CHECK(v.position_world.y >= -1e-4f);
        CHECK(v.position_world.y <= scene->room_height_m + 1e-4f);
    }
}

TEST_CASE("Scene errors name the file and line", "[render][scene]") {
    auto bad = parseSceneDescription("eye_height 1.7\n\ncube 1 2\n", "s.txt");
    REQUIRE_FALSE(bad.ok());
    CHECK(bad.error().message.find("s.txt:3") != std::string::npos);

    auto unknown = parseSceneDescription("# c\nteapot 1\n", "s.txt");
    REQUIRE_FALSE(unknown.ok());
    CHECK(unknown.error().message.find("s.txt:2") != std::string::npos);
    CHECK(unknown.error().message.find("teapot") != std::string::npos);

    CHECK_FALSE(parseSceneDescription("eye_height nan\n", "s").ok());
    CHECK_FALSE(parseSceneDescription("floor 0.5 0.5 2\n", "s").ok());      // colour out of 0..1
    CHECK_FALSE(parseSceneDescription("wall up N 1 0 0\n", "s").ok());      // no such side
    CHECK_FALSE(parseSceneDescription("wall north Q 1 0 0\n", "s").ok());   // no stroke font for Q
    CHECK_FALSE(parseSceneDescription("room 12 3 4\n", "s").ok());          // trailing value
}

TEST_CASE("A cube adds 12 triangles around its centre", "[render][scene]") {
    auto base = parseSceneDescription("room 5 3\n", "s");
    auto one = parseSceneDescription("room 5 3\ncube 1 1 -2 0.5 1 0 0\n", "s");
    REQUIRE((base.ok() && one.ok()));
    const auto a = buildSceneTriangles(*base), b = buildSceneTriangles(*one);
    REQUIRE(b.size() == a.size() + 36);
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    // Cubes come after the walls and before the fixation cross (its 2 quads = the last 12 vertices).
    for (size_t i = a.size() - 12; i < a.size() + 24; ++i) {
        lo = glm::min(lo, b[i].position_world);
        hi = glm::max(hi, b[i].position_world);
    }
    CHECK(lo == glm::vec3(0.5f, 0.5f, -2.5f));
    CHECK(hi == glm::vec3(1.5f, 1.5f, -1.5f));
}
