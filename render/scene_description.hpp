// The test scene (assets/scene.txt): a room with a floor grid, coloured walls with compass letters, a horizon line
// at eye height, cubes at known positions and a fixation cross. Parsing and triangle generation are pure (no GL, no
// file IO) so they can be tested; scene.hpp loads the file and uploads the mesh. Frame: world (+Y up, -Z north,
// +X east; the head starts facing north). Units: m; colours linear 0..1.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "tracker/expected.hpp"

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
    float eye_height_m = 1.675f;       // m, where the horizon line and the fixation cross are drawn
    float room_half_size_m = 12.0f;    // m, walls at x, z = +-this
    float room_height_m = 3.5f;        // m
    glm::vec3 floor_color{0.22f, 0.22f, 0.24f};
    glm::vec3 ceiling_color{0.35f, 0.35f, 0.38f};
    float grid_spacing_m = 1.0f;       // m, floor grid pitch
    float grid_line_width_m = 0.03f;   // m
    glm::vec3 grid_color{0.75f, 0.75f, 0.75f};
    glm::vec3 horizon_color{1.0f, 1.0f, 1.0f};
    float horizon_width_m = 0.06f;     // m
    float cross_distance_m = 2.0f;     // m ahead (-Z) of the start position
    float cross_half_size_m = 0.12f;   // m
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

// Triangles (3 vertices each) for the whole scene, colours with fixed per-face shading baked in.
std::vector<SceneVertex> buildSceneTriangles(const SceneDescription& scene);

}  // namespace riftlab::render
