// A grid of rectangles over one eye's viewport, two triangles each, and the interpolation-error measure that showed
// a mesh carrying the distorted points per vertex needs ~2000 cells per eye for half a pixel (docs/render.md). The
// distortion pass draws no mesh (one triangle per lens-area band, render/lens_area.hpp: a grid's
// diagonals made llvmpipe shade ~6 % of the blocks twice); the grid is the tool the tests and docs/render.md
// measure meshes with. Pure GLM, no GL. Coordinates: uv 0..1 over the eye viewport
// (y up); sample points 0..1 over the eye's buffer.
#pragma once

#include <array>
#include <functional>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <optional>
#include <vector>

#include "render/stereo_math.hpp"

namespace riftlab::render {

// A uniform grid of cells over one eye's viewport (columns x rows), what meshInterpolationError measures.
struct DistortionMesh {
    struct Cell {
        glm::vec2 uv0{0.0f};  // lower-left corner, uv over the eye viewport
        glm::vec2 uv1{1.0f};  // upper-right corner
    };
    std::vector<Cell> cells;
};
DistortionMesh distortionGrid(int columns, int rows);

// What the shader computes at output point tc (normalized over the output, inside the eye's viewport): the point in
// the eye's buffer, 0..1 over that buffer, not clamped (outside 0..1 the pixel is black); nullopt where the
// direction leaves the front (timewarp). E.g. distortedSampleUnclamped, then timewarpSample.
using SampleMapping = std::function<std::optional<glm::vec2>(const glm::vec2& tc)>;

// The three channels' mappings of the distortion pass without timewarp, for one eye (distortedSampleUnclamped).
std::array<SampleMapping, 3> distortionMappings(const DistortionUniforms& u, const glm::vec4& viewport);

struct MeshError {
    double buffer_px = 0.0;    // eye-buffer px: how far from the exact point a pixel samples
    double output_px = 0.0;    // output px: the same error carried back through the mapping's local Jacobian, i.e.
                               // how far the shown content sits from where the exact formula puts it
    glm::vec2 worst_uv{0.0f};  // where the largest output-px error is, uv over the eye viewport
};

// Largest interpolation error of one rectangle (uv0..uv1), over probes x probes points, counting the points whose
// exact sample lies inside the buffer (elsewhere the pixel is black anyway).
MeshError cellInterpolationError(const SampleMapping& exact, const glm::vec4& viewport, const glm::vec2& uv0,
                                 const glm::vec2& uv1, const glm::ivec2& eye_buffer_px, const glm::ivec2& output_px,
                                 int probes);

// The same over every cell of a mesh (the largest).
MeshError meshInterpolationError(const SampleMapping& exact, const glm::vec4& viewport, const DistortionMesh& mesh,
                                 const glm::ivec2& eye_buffer_px, const glm::ivec2& output_px, int probes = 8);

}  // namespace riftlab::render
