// The test scene (assets/scene.txt): a room with a floor grid, coloured walls with compass letters, a horizon line
// at eye height, cubes at known positions and a fixation cross. Parsing and triangle generation are pure (no GL, no
// file IO) so they can be tested; scene.hpp loads the file and uploads the mesh. Frame: world (+Y up, -Z north,
// +X east; the head starts facing north). Units: m; colours linear 0..1.
#pragma once

#include <array>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"

namespace riftlab::render {

enum class Compass { kNorth, kEast, kSouth, kWest };

struct WallDescription {
    Compass side = Compass::kNorth;
    glm::vec3 color{0.5f};
    char letter = 'N';  // one of N, E, S, W (drawn in strokes), or '-' for none
};

struct CubeDescription {
    glm::vec3 center_world{0.0f};  // m
    float half_size_m = 0.1f;      // m
    glm::vec3 color{1.0f};
};

struct SceneDescription {
    float eye_height_m = 1.675f;     // m, where the horizon line and the fixation cross are drawn
    float room_half_size_m = 12.0f;  // m, walls at x, z = +-this
    float room_height_m = 3.5f;      // m
    glm::vec3 floor_color{0.22f, 0.22f, 0.24f};
    glm::vec3 ceiling_color{0.35f, 0.35f, 0.38f};
    float grid_spacing_m = 1.0f;      // m, floor grid pitch
    float grid_line_width_m = 0.03f;  // m
    glm::vec3 grid_color{0.75f, 0.75f, 0.75f};
    glm::vec3 horizon_color{1.0f, 1.0f, 1.0f};
    float horizon_width_m = 0.06f;    // m
    float cross_distance_m = 2.0f;    // m ahead (-Z) of the start position
    float cross_half_size_m = 0.12f;  // m
    glm::vec3 cross_color{1.0f, 1.0f, 1.0f};
    glm::vec3 clear_color{0.05f, 0.05f, 0.08f};
    std::vector<WallDescription> walls;
    std::vector<CubeDescription> cubes;
};

// Parses the scene text: one `keyword values...` per line, `#` comments. Errors name `source_name:line`.
Expected<SceneDescription> parseSceneDescription(std::string_view text, const std::string& source_name);

struct SceneVertex {
    glm::vec3 position_world;
    glm::vec3 color;
};

// Triangles (3 vertices each) for the whole scene, colours with fixed per-face shading baked in, in drawing order
// for the painter's algorithm: the room's inside (floor, ceiling, walls), then what lies on it (floor grid, horizon
// lines, letters), then the objects (cubes, then the fixation cross).
std::vector<SceneVertex> buildSceneTriangles(const SceneDescription& scene);

// What the painter's algorithm needs besides the triangles: llvmpipe spends ~14 % of the scene pass on the depth
// test, and for this scene a back-to-front order is exact wherever the eye is inside the room and outside the objects.
// From inside the box-shaped room none of its faces hides another; what lies on them is drawn after them; every
// object is inside the room, off the wall decorations, so it hides them and not the other way round; and two
// disjoint boxes are ordered by a separating plane (the one on the eye's side hides the other, never the reverse).
// An object may stand on the floor: then the one difference from the depth test is the floor grid's 5 mm lift at
// its foot, where the depth test lets a grid line in front cover the object's lowest 5 mm (under a pixel beyond
// ~0.5 m; the GL test compares the two).
struct SceneObject {
    int first_vertex = 0, vertex_count = 0;      // in buildSceneTriangles' order
    glm::vec3 min_world{0.0f}, max_world{0.0f};  // m, the object's box
    bool closed = false;  // a cube: its faces wind counter-clockwise seen from outside (back faces culled)
};
struct SceneLayout {
    int background_vertices = 0;  // room and decorations: vertices [0, this)
    // The floor and the ceiling: 6 vertices each (one flat-coloured quad) from these, before the walls' gradient.
    int floor_first_vertex = 0, ceiling_first_vertex = 0;
    // The only triangles whose colour varies across them (the walls' gradient): vertices [first, first + count),
    // inside the background. Everything else has one colour per triangle and is drawn without interpolation.
    int gradient_first_vertex = 0, gradient_vertex_count = 0;
    std::vector<SceneObject> objects;  // then these, in file order
    bool painter_ok = false;           // objects inside the room (on or above the floor), boxes pairwise disjoint
    std::string painter_off_reason;    // why not, when not
};
SceneLayout sceneLayout(const SceneDescription& scene);

// The objects back to front as seen from eye_world, or nullopt when the eye is where the painter's order is not
// exact (outside the room's inside or within near_m of an object's box; also whenever !layout.painter_ok): then
// draw everything with the depth test.
std::optional<std::vector<int>> painterOrder(const SceneDescription& scene, const SceneLayout& layout,
                                             const glm::vec3& eye_world, float near_m);

}  // namespace riftlab::render
