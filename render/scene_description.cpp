#include "render/scene_description.hpp"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <sstream>

namespace riftlab::render {

namespace {

Error parseError(const std::string& source, int line, const std::string& what) {
    return makeError(ErrorCode::kParse, source + ":" + std::to_string(line) + ": " + what);
}

// Reads exactly n floats from the rest of the line; false when fewer, more, or not numbers (NaN/inf rejected).
bool readFloats(std::istringstream& in, float* out, int n) {
    for (int i = 0; i < n; ++i) {
        if (!(in >> out[i]) || !std::isfinite(out[i])) return false;
    }
    std::string extra;
    return !(in >> extra);
}

bool readColor(std::istringstream& in, glm::vec3& c) {
    float v[3];
    if (!readFloats(in, v, 3)) return false;
    for (float x : v) {
        if (x < 0.0f || x > 1.0f) return false;
    }
    c = glm::vec3(v[0], v[1], v[2]);
    return true;
}

// The wall a compass side names: its outward direction (from the room centre), seen from inside.
glm::vec3 wallOutward(Compass side) {
    switch (side) {
        case Compass::kNorth:
            return {0.0f, 0.0f, -1.0f};
        case Compass::kEast:
            return {1.0f, 0.0f, 0.0f};
        case Compass::kSouth:
            return {0.0f, 0.0f, 1.0f};
        case Compass::kWest:
            return {-1.0f, 0.0f, 0.0f};
    }
    return {0.0f, 0.0f, -1.0f};
}

void addQuad(std::vector<SceneVertex>& v, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
             const glm::vec3& d, const glm::vec3& color_ab, const glm::vec3& color_cd) {
    // a-b-c-d around the quad; a, b take color_ab (e.g. bottom), c, d color_cd (top).
    v.push_back({a, color_ab});
    v.push_back({b, color_ab});
    v.push_back({c, color_cd});
    v.push_back({a, color_ab});
    v.push_back({c, color_cd});
    v.push_back({d, color_cd});
}

void addQuad(std::vector<SceneVertex>& v, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
             const glm::vec3& d, const glm::vec3& color) {
    addQuad(v, a, b, c, d, color, color);
}

// A stroke of width w from p to q in a plane spanned by unit vectors u (right) and up, offset along normal n.
void addStroke(std::vector<SceneVertex>& v, const glm::vec3& p, const glm::vec3& q, const glm::vec3& n, float w,
               const glm::vec3& color) {
    const glm::vec3 along = glm::normalize(q - p);
    const glm::vec3 side = glm::normalize(glm::cross(n, along)) * (0.5f * w);
    const glm::vec3 ext = along * (0.5f * w);  // square caps so joints close
    addQuad(v, p - ext - side, q + ext - side, q + ext + side, p - ext + side, color);
}

// Stroke fonts for the four compass letters, in a unit box (x right, y up).
std::vector<std::array<float, 4>> letterStrokes(char letter) {
    switch (letter) {
        case 'N':
            return {{0, 0, 0, 1}, {0, 1, 1, 0}, {1, 0, 1, 1}};
        case 'E':
            return {{0, 0, 0, 1}, {0, 1, 1, 1}, {0, 0.5f, 0.7f, 0.5f}, {0, 0, 1, 0}};
        case 'S':
            return {{1, 1, 0, 1}, {0, 1, 0, 0.5f}, {0, 0.5f, 1, 0.5f}, {1, 0.5f, 1, 0}, {1, 0, 0, 0}};
        case 'W':
            return {{0, 1, 0.25f, 0}, {0.25f, 0, 0.5f, 0.6f}, {0.5f, 0.6f, 0.75f, 0}, {0.75f, 0, 1, 1}};
        default:
            return {};
    }
}

void addCube(std::vector<SceneVertex>& v, const CubeDescription& cube) {
    const glm::vec3 c = cube.center_world;
    const float h = cube.half_size_m;
    auto p = [&](float x, float y, float z) { return c + h * glm::vec3(x, y, z); };
    // Fixed shading per face so edges read without lighting: top brightest, bottom darkest.
    addQuad(v, p(-1, 1, 1), p(1, 1, 1), p(1, 1, -1), p(-1, 1, -1), cube.color * 1.0f);      // +Y
    addQuad(v, p(-1, -1, -1), p(1, -1, -1), p(1, -1, 1), p(-1, -1, 1), cube.color * 0.4f);  // -Y
    addQuad(v, p(-1, -1, 1), p(1, -1, 1), p(1, 1, 1), p(-1, 1, 1), cube.color * 0.8f);      // +Z
    addQuad(v, p(1, -1, -1), p(-1, -1, -1), p(-1, 1, -1), p(1, 1, -1), cube.color * 0.7f);  // -Z
    addQuad(v, p(1, -1, 1), p(1, -1, -1), p(1, 1, -1), p(1, 1, 1), cube.color * 0.6f);      // +X
    addQuad(v, p(-1, -1, -1), p(-1, -1, 1), p(-1, 1, 1), p(-1, 1, -1), cube.color * 0.9f);  // -X
}

}  // namespace

namespace {
constexpr std::size_t kMaxSceneCubes = 10000;
constexpr float kMaxRoomM = 1000.0f;       // m
constexpr float kMaxGridLines = 10000.0f;  // per direction
}  // namespace

Expected<SceneDescription> parseSceneDescription(std::string_view text, const std::string& source_name) {
    SceneDescription scene;
    std::istringstream lines{std::string(text)};
    std::string line;
    int line_no = 0;
    while (std::getline(lines, line)) {
        ++line_no;
        if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
        std::istringstream in(line);
        std::string key;
        if (!(in >> key)) continue;
        float f[4];
        bool ok = true;
        if (key == "eye_height") {
            ok = readFloats(in, f, 1) && f[0] > 0.0f;
            scene.eye_height_m = f[0];
        } else if (key == "room") {
            ok = readFloats(in, f, 2) && f[0] > 0.0f && f[1] > 0.0f;
            scene.room_half_size_m = f[0];
            scene.room_height_m = f[1];
        } else if (key == "floor") {
            ok = readColor(in, scene.floor_color);
        } else if (key == "ceiling") {
            ok = readColor(in, scene.ceiling_color);
        } else if (key == "clear") {
            ok = readColor(in, scene.clear_color);
        } else if (key == "grid") {
            ok = (in >> f[0] >> f[1]) && f[0] > 0.0f && f[1] > 0.0f && f[1] < f[0] && readColor(in, scene.grid_color);
            scene.grid_spacing_m = f[0];
            scene.grid_line_width_m = f[1];
        } else if (key == "horizon") {
            ok = (in >> f[0]) && f[0] > 0.0f && readColor(in, scene.horizon_color);
            scene.horizon_width_m = f[0];
        } else if (key == "cross") {
            ok = (in >> f[0] >> f[1]) && f[0] > 0.0f && f[1] > 0.0f && readColor(in, scene.cross_color);
            scene.cross_distance_m = f[0];
            scene.cross_half_size_m = f[1];
        } else if (key == "wall") {
            std::string side, letter;
            WallDescription wall;
            if (!(in >> side >> letter)) {
                ok = false;
            } else {
                if (side == "north")
                    wall.side = Compass::kNorth;
                else if (side == "east")
                    wall.side = Compass::kEast;
                else if (side == "south")
                    wall.side = Compass::kSouth;
                else if (side == "west")
                    wall.side = Compass::kWest;
                else
                    return parseError(source_name, line_no, "unknown wall side '" + side + "' (north|east|south|west)");
                if (letter.size() != 1 || (letter[0] != '-' && letterStrokes(letter[0]).empty())) {
                    return parseError(source_name, line_no, "wall letter must be one of N E S W or -");
                }
                wall.letter = letter[0];
                ok = readColor(in, wall.color);
                scene.walls.push_back(wall);
            }
        } else if (key == "cube") {
            CubeDescription cube;
            ok = (in >> f[0] >> f[1] >> f[2] >> f[3]) && std::isfinite(f[0]) && std::isfinite(f[1]) &&
                 std::isfinite(f[2]) && f[3] > 0.0f && readColor(in, cube.color);
            cube.center_world = glm::vec3(f[0], f[1], f[2]);
            cube.half_size_m = f[3];
            scene.cubes.push_back(cube);
        } else {
            return parseError(source_name, line_no, "unknown keyword '" + key + "'");
        }
        if (!ok) return parseError(source_name, line_no, "bad values for '" + key + "' (see assets/scene.txt)");
        if (scene.cubes.size() > kMaxSceneCubes || scene.walls.size() > kMaxSceneCubes) {
            return parseError(source_name, line_no, "more than " + std::to_string(kMaxSceneCubes) + " cubes or walls");
        }
    }
    // Geometry within bounds (issue 27 item 9: `room 1e7` asked for gigabytes of grid lines).
    if (!(scene.room_half_size_m <= kMaxRoomM && scene.room_height_m <= kMaxRoomM && scene.eye_height_m <= kMaxRoomM)) {
        return parseError(source_name, line_no,
                          "the room (and the eye height) must be within " + std::to_string(int(kMaxRoomM)) + " m");
    }
    if (!(2.0f * scene.room_half_size_m / scene.grid_spacing_m <= kMaxGridLines)) {
        return parseError(source_name, line_no,
                          "the floor grid would have over " + std::to_string(int(kMaxGridLines)) +
                              " lines per direction: a larger grid spacing or a smaller room");
    }
    return scene;
}

namespace {

constexpr float kGridLift = 0.005f;        // m, the floor grid above the floor
constexpr float kDecorationInset = 0.01f;  // m, horizon lines and letters in front of the walls

// The triangles and, when layout is given, where the objects are.
std::vector<SceneVertex> buildScene(const SceneDescription& s, SceneLayout* layout) {
    std::vector<SceneVertex> v;
    const float r = s.room_half_size_m, hgt = s.room_height_m;
    const glm::vec3 up(0.0f, 1.0f, 0.0f);

    // The room's inside: floor, ceiling, walls (darker at the floor so up and down read at a glance).
    if (layout) layout->floor_first_vertex = static_cast<int>(v.size());
    addQuad(v, {-r, 0, r}, {r, 0, r}, {r, 0, -r}, {-r, 0, -r}, s.floor_color);
    if (layout) layout->ceiling_first_vertex = static_cast<int>(v.size());
    addQuad(v, {-r, hgt, -r}, {r, hgt, -r}, {r, hgt, r}, {-r, hgt, r}, s.ceiling_color);
    const auto wallFrame = [&](const WallDescription& wall, glm::vec3& a, glm::vec3& b, glm::vec3& out) {
        out = wallOutward(wall.side);
        const glm::vec3 right = glm::cross(out, up);  // to the viewer's right when facing the wall
        a = out * r - right * r;
        b = out * r + right * r;
    };
    if (layout) layout->gradient_first_vertex = static_cast<int>(v.size());
    for (const WallDescription& wall : s.walls) {
        glm::vec3 a, b, out;
        wallFrame(wall, a, b, out);
        addQuad(v, a, b, b + up * hgt, a + up * hgt, wall.color * 0.6f, wall.color);
    }
    if (layout) layout->gradient_vertex_count = static_cast<int>(v.size()) - layout->gradient_first_vertex;

    // On it: the floor grid (thin quads just above the floor, one per line in each direction), then per wall the
    // horizon line and the letter.
    const float hw = 0.5f * s.grid_line_width_m;
    const int n = static_cast<int>(std::floor((r - hw) / s.grid_spacing_m));  // lines stay inside the walls
    for (int i = -n; i <= n; ++i) {
        const float c = static_cast<float>(i) * s.grid_spacing_m;
        addQuad(v, {c - hw, kGridLift, r}, {c + hw, kGridLift, r}, {c + hw, kGridLift, -r}, {c - hw, kGridLift, -r},
                s.grid_color);
        addQuad(v, {-r, kGridLift, c + hw}, {r, kGridLift, c + hw}, {r, kGridLift, c - hw}, {-r, kGridLift, c - hw},
                s.grid_color);
    }
    for (const WallDescription& wall : s.walls) {
        glm::vec3 a, b, out;
        wallFrame(wall, a, b, out);
        const glm::vec3 right = glm::cross(out, up), centre = out * r;
        const glm::vec3 inward = -out * kDecorationInset;
        const float y = s.eye_height_m;
        const glm::vec3 hw_up = up * (0.5f * s.horizon_width_m);
        addQuad(v, a + inward + up * y - hw_up, b + inward + up * y - hw_up, b + inward + up * y + hw_up,
                a + inward + up * y + hw_up, s.horizon_color);

        const float letter_h = 1.0f, letter_w = 0.8f, stroke = 0.14f;
        const glm::vec3 origin = centre + inward + up * (y + 0.4f) - right * (0.5f * letter_w);
        for (const auto& st : letterStrokes(wall.letter)) {
            const glm::vec3 p = origin + right * (st[0] * letter_w) + up * (st[1] * letter_h);
            const glm::vec3 q = origin + right * (st[2] * letter_w) + up * (st[3] * letter_h);
            addStroke(v, p, q, -out, stroke, glm::vec3(1.0f) - 0.85f * wall.color);
        }
    }
    if (layout) layout->background_vertices = static_cast<int>(v.size());

    const auto addObject = [&](size_t first, bool closed) {
        if (!layout) return;
        SceneObject o;
        o.first_vertex = static_cast<int>(first);
        o.vertex_count = static_cast<int>(v.size() - first);
        o.min_world = o.max_world = v[first].position_world;
        for (size_t i = first; i < v.size(); ++i) {
            o.min_world = glm::min(o.min_world, v[i].position_world);
            o.max_world = glm::max(o.max_world, v[i].position_world);
        }
        o.closed = closed;
        layout->objects.push_back(o);
    };
    for (const CubeDescription& cube : s.cubes) {
        const size_t first = v.size();
        addCube(v, cube);
        addObject(first, true);
    }

    // Fixation cross facing the start position.
    const size_t first = v.size();
    const glm::vec3 cc(0.0f, s.eye_height_m, -s.cross_distance_m);
    const float cs = s.cross_half_size_m, cw = 0.1f * s.cross_half_size_m;
    addQuad(v, cc + glm::vec3(-cs, -cw, 0), cc + glm::vec3(cs, -cw, 0), cc + glm::vec3(cs, cw, 0),
            cc + glm::vec3(-cs, cw, 0), s.cross_color);
    addQuad(v, cc + glm::vec3(-cw, -cs, 0.001f), cc + glm::vec3(cw, -cs, 0.001f), cc + glm::vec3(cw, cs, 0.001f),
            cc + glm::vec3(-cw, cs, 0.001f), s.cross_color);
    addObject(first, false);
    return v;
}

// Whether boxes a and b are apart along some axis, and on which side of the gap the eye is.
struct Separation {
    bool apart = false;
    bool eye_on_a_side = false;  // along some axis the eye is on a's side of a gap (so b cannot hide a)
    bool eye_on_b_side = false;
};
Separation separation(const SceneObject& a, const SceneObject& b, const glm::vec3& eye) {
    Separation s;
    for (int k = 0; k < 3; ++k) {
        if (a.max_world[k] < b.min_world[k]) {
            s.apart = true;
            if (eye[k] <= a.max_world[k]) s.eye_on_a_side = true;
            if (eye[k] >= b.min_world[k]) s.eye_on_b_side = true;
        } else if (b.max_world[k] < a.min_world[k]) {
            s.apart = true;
            if (eye[k] >= a.min_world[k]) s.eye_on_a_side = true;
            if (eye[k] <= b.max_world[k]) s.eye_on_b_side = true;
        }
    }
    return s;
}

}  // namespace

std::vector<SceneVertex> buildSceneTriangles(const SceneDescription& s) { return buildScene(s, nullptr); }

SceneLayout sceneLayout(const SceneDescription& s) {
    SceneLayout layout;
    (void)buildScene(s, &layout);
    const float r = s.room_half_size_m - kDecorationInset, hgt = s.room_height_m;
    for (size_t i = 0; i < layout.objects.size(); ++i) {
        const SceneObject& o = layout.objects[i];
        const bool inside = o.min_world.x > -r && o.max_world.x < r && o.min_world.z > -r && o.max_world.z < r &&
                            o.min_world.y >= 0.0f && o.max_world.y < hgt;
        if (!inside) {
            layout.painter_off_reason =
                "object " + std::to_string(i) + " is not inside the room clear of the decorations";
            return layout;
        }
        for (size_t j = 0; j < i; ++j) {
            if (!separation(o, layout.objects[j], glm::vec3(0.0f)).apart) {
                layout.painter_off_reason = "objects " + std::to_string(j) + " and " + std::to_string(i) + " overlap";
                return layout;
            }
        }
    }
    layout.painter_ok = true;
    return layout;
}

std::optional<std::vector<int>> painterOrder(const SceneDescription& s, const SceneLayout& layout, const glm::vec3& eye,
                                             float near_m) {
    if (!layout.painter_ok || !(std::isfinite(eye.x) && std::isfinite(eye.y) && std::isfinite(eye.z))) {
        return std::nullopt;
    }
    // Inside the room, clear of its decorations by the near plane: from there no room face hides another.
    const float r = s.room_half_size_m - kDecorationInset - near_m;
    const bool inside_room =
        std::abs(eye.x) < r && std::abs(eye.z) < r && eye.y > kGridLift + near_m && eye.y < s.room_height_m - near_m;
    if (!inside_room) {
        return std::nullopt;
    }
    const int n = static_cast<int>(layout.objects.size());
    for (const SceneObject& o : layout.objects) {
        const bool inside_box =
            glm::all(glm::greaterThan(eye, o.min_world - near_m)) && glm::all(glm::lessThan(eye, o.max_world + near_m));
        if (inside_box) {
            return std::nullopt;
        }
    }
    // b must be drawn before a when b cannot hide a but a may hide b.
    const auto mustPrecede = [&](int b, int a) {
        const Separation sep = separation(layout.objects[a], layout.objects[b], eye);
        return sep.eye_on_a_side && !sep.eye_on_b_side;
    };
    const auto distance2 = [&](int i) {
        const glm::vec3 c = 0.5f * (layout.objects[i].min_world + layout.objects[i].max_world) - eye;
        return glm::dot(c, c);
    };
    std::vector<int> order, left;
    for (int i = 0; i < n; ++i) left.push_back(i);
    while (!left.empty()) {
        // The first object no other remaining one must precede; the farthest of them (or of all, in a cycle).
        int pick = -1;
        for (int candidate : left) {
            bool free = true;
            for (int other : left) free = free && (other == candidate || !mustPrecede(other, candidate));
            if (free && (pick < 0 || distance2(candidate) > distance2(pick))) pick = candidate;
        }
        if (pick < 0) {
            pick = left.front();
            for (int candidate : left) pick = distance2(candidate) > distance2(pick) ? candidate : pick;
        }
        order.push_back(pick);
        left.erase(std::find(left.begin(), left.end(), pick));
    }
    return order;
}

}  // namespace riftlab::render
