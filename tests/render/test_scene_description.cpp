// SceneDescriptionTest: the scene file parses, errors name the line, the mesh stays cheap and inside the room, and
// the painter's order (layout, winding, back-to-front order, fallbacks).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <limits>
#include <sstream>
#include <tuple>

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
    CHECK_FALSE(parseSceneDescription("floor 0.5 0.5 2\n", "s").ok());     // colour out of 0..1
    CHECK_FALSE(parseSceneDescription("wall up N 1 0 0\n", "s").ok());     // no such side
    CHECK_FALSE(parseSceneDescription("wall north Q 1 0 0\n", "s").ok());  // no stroke font for Q
    CHECK_FALSE(parseSceneDescription("room 12 3 4\n", "s").ok());         // trailing value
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

TEST_CASE("Only the walls' gradient varies in colour across a triangle: the rest can be drawn flat",
          "[render][scene]") {
    // Scene draws the gradient range with interpolated colour and everything else with flat (provoking-vertex)
    // colour; a triangle outside the range with differing vertex colours would be drawn wrong.
    auto scene = parseSceneDescription(readAsset(), "assets/scene.txt");
    REQUIRE(scene.ok());
    const SceneLayout layout = sceneLayout(*scene);
    const auto tris = buildSceneTriangles(*scene);
    const int g0 = layout.gradient_first_vertex, g1 = g0 + layout.gradient_vertex_count;
    CHECK(g0 % 3 == 0);
    CHECK(g1 % 3 == 0);
    CHECK(g1 <= layout.background_vertices);
    CHECK(layout.gradient_vertex_count == static_cast<int>(scene->walls.size()) * 6);
    int varying = 0;
    for (int i = 0; i < static_cast<int>(tris.size()); i += 3) {
        const bool one_colour = tris[i].color == tris[i + 1].color && tris[i].color == tris[i + 2].color;
        INFO("triangle " << i / 3);
        if (i < g0 || i >= g1) CHECK(one_colour);
        varying += one_colour ? 0 : 1;
    }
    CHECK(varying == layout.gradient_vertex_count / 3);  // every wall triangle has its gradient
}

TEST_CASE("The floor and the ceiling are one flat quad each, before the walls", "[render][scene]") {
    // Scene::drawBackToFront may leave one of them out and clear with its colour instead.
    auto scene = parseSceneDescription(readAsset(), "assets/scene.txt");
    REQUIRE(scene.ok());
    const SceneLayout layout = sceneLayout(*scene);
    const auto tris = buildSceneTriangles(*scene);
    const float r = scene->room_half_size_m;
    for (const auto& [first, y, colour] :
         {std::tuple{layout.floor_first_vertex, 0.0f, scene->floor_color},
          std::tuple{layout.ceiling_first_vertex, scene->room_height_m, scene->ceiling_color}}) {
        REQUIRE(first + 6 <= layout.gradient_first_vertex);
        glm::vec2 lo(1e9f), hi(-1e9f);
        for (int i = first; i < first + 6; ++i) {
            CHECK(tris[i].position_world.y == y);
            CHECK(tris[i].color == colour);
            lo = glm::min(lo, glm::vec2(tris[i].position_world.x, tris[i].position_world.z));
            hi = glm::max(hi, glm::vec2(tris[i].position_world.x, tris[i].position_world.z));
        }
        CHECK(lo == glm::vec2(-r));  // the whole face
        CHECK(hi == glm::vec2(r));
    }
    CHECK(layout.floor_first_vertex != layout.ceiling_first_vertex);
}

TEST_CASE("Painter's layout: the DK1 scene qualifies, cubes wind outwards, bad scenes fall back to the depth test",
          "[render][scene][painter]") {
    auto scene = parseSceneDescription(readAsset(), "assets/scene.txt");
    REQUIRE(scene.ok());
    const SceneLayout layout = sceneLayout(*scene);
    INFO(layout.painter_off_reason);
    CHECK(layout.painter_ok);
    REQUIRE(layout.objects.size() == scene->cubes.size() + 1);  // the cubes, then the cross
    const auto tris = buildSceneTriangles(*scene);
    CHECK(layout.objects.back().first_vertex + layout.objects.back().vertex_count == static_cast<int>(tris.size()));
    for (const SceneObject& o : layout.objects) {
        if (!o.closed) continue;
        const glm::vec3 centre = 0.5f * (o.min_world + o.max_world);
        for (int i = o.first_vertex; i < o.first_vertex + o.vertex_count; i += 3) {
            const glm::vec3 a = tris[i].position_world, b = tris[i + 1].position_world, c = tris[i + 2].position_world;
            // Counter-clockwise seen from outside: the right-hand normal points away from the centre.
            CHECK(glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0f - centre) > 0.0f);
        }
    }
    auto overlapping = parseSceneDescription("room 5 3\ncube 0 1 -2 0.5 1 0 0\ncube 0.4 1 -2 0.5 0 1 0\n", "s");
    auto through_floor = parseSceneDescription("room 5 3\ncube 0 0.2 -2 0.5 1 0 0\n", "s");
    auto on_floor = parseSceneDescription("room 5 3\ncube 0 0.5 -2 0.5 1 0 0\n", "s");
    auto through_wall = parseSceneDescription("room 5 3\ncube 4.6 1 -2 0.5 1 0 0\n", "s");
    REQUIRE((on_floor.ok() && through_wall.ok()));
    CHECK(sceneLayout(*on_floor).painter_ok);
    CHECK_FALSE(sceneLayout(*through_wall).painter_ok);
    REQUIRE((overlapping.ok() && through_floor.ok()));
    CHECK_FALSE(sceneLayout(*overlapping).painter_ok);
    CHECK_FALSE(sceneLayout(*through_floor).painter_ok);
    CHECK_FALSE(painterOrder(*overlapping, sceneLayout(*overlapping), glm::vec3(0, 1.6f, 0), 0.01f));
}

TEST_CASE("Painter's order: far before near, from either side; no order outside the room or inside an object",
          "[render][scene][painter]") {
    // Two cubes on the line of sight north of the origin, and the cross (object 2) 2 m north.
    auto scene = parseSceneDescription("room 10 3\ncube 0 1.675 -4 0.3 1 0 0\ncube 0 1.675 -8 0.3 0 1 0\n", "s");
    REQUIRE(scene.ok());
    const SceneLayout layout = sceneLayout(*scene);
    REQUIRE(layout.painter_ok);
    const auto from_south = painterOrder(*scene, layout, glm::vec3(0.0f, 1.675f, 0.0f), 0.01f);
    REQUIRE(from_south);
    CHECK(*from_south == std::vector<int>{1, 0, 2});  // 8 m, 4 m, then the cross at 2 m
    const auto from_north = painterOrder(*scene, layout, glm::vec3(0.0f, 1.675f, -9.5f), 0.01f);
    REQUIRE(from_north);
    CHECK(*from_north == std::vector<int>{2, 0, 1});
    CHECK_FALSE(painterOrder(*scene, layout, glm::vec3(0.0f, 1.675f, 12.0f), 0.01f));    // outside the room
    CHECK_FALSE(painterOrder(*scene, layout, glm::vec3(0.0f, -0.5f, 0.0f), 0.01f));      // under the floor
    CHECK_FALSE(painterOrder(*scene, layout, glm::vec3(0.0f, 1.675f, -4.1f), 0.01f));    // inside a cube
    CHECK_FALSE(painterOrder(*scene, layout, glm::vec3(0.0f, 1.675f, -4.305f), 0.01f));  // within the near plane
    CHECK_FALSE(painterOrder(*scene, layout, glm::vec3(std::nanf(""), 1.0f, 0.0f), 0.01f));
}
