// A grid of rectangles over one eye's viewport, two triangles each, and the interpolation-error measure that showed
// a mesh carrying the distorted points per vertex needs ~2000 cells per eye for half a pixel (docs/render.md). The
// distortion pass no longer draws this grid (it draws one triangle per eye under the lens-area bands,
// render/lens_area.hpp: the grid's diagonals made llvmpipe shade ~6 % of the blocks twice); the grid stays as the
// tool the tests and docs/render.md measure meshes with. Pure GLM, no GL. Coordinates: uv 0..1 over the eye viewport
// (y up); sample points 0..1 over the eye's buffer.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "render/stereo_math.hpp"

namespace riftlab::render {

struct DistortionMeshParams {
    int columns = 8;   // cells across the eye viewport
    int rows = 10;     // cells down
    int probes = 9;    // probes x probes points per cell (edges included) for the visibility test
};

struct DistortionMesh {
    struct Cell {
        glm::vec2 uv0{0.0f};  // lower-left corner, uv over the eye viewport
        glm::vec2 uv1{1.0f};  // upper-right corner
    };
    std::vector<Cell> cells;          // visible cells first, then the all-black ones
    int visible_cells = 0;
    // GL buffers: 4 vertices per cell (uv), two triangles (v00, v10, v11), (v00, v11, v01) per cell.
    std::vector<glm::vec2> vertices() const;
    std::vector<unsigned> indices(unsigned first_vertex = 0) const;
    int visibleIndexCount() const { return 6 * visible_cells; }
    int indexCount() const { return 6 * static_cast<int>(cells.size()); }
};

// What the shader computes at output point tc (normalized over the output, inside the eye's viewport): the point in
// the eye's buffer, 0..1 over that buffer, not clamped (outside 0..1 the pixel is black); nullopt where the
// direction leaves the front (timewarp). E.g. distortedSampleUnclamped, then timewarpSample.
using SampleMapping = std::function<std::optional<glm::vec2>(const glm::vec2& tc)>;

// The three channels' mappings of the distortion pass without timewarp, for one eye (distortedSampleUnclamped).
std::array<SampleMapping, 3> distortionMappings(const DistortionUniforms& u, const glm::vec4& viewport);

struct MeshError {
    double buffer_px = 0.0;   // eye-buffer px: how far from the exact point a pixel samples
    double output_px = 0.0;   // output px: the same error carried back through the mapping's local Jacobian, i.e.
                              // how far the shown content sits from where the exact formula puts it
    glm::vec2 worst_uv{0.0f}; // where the largest output-px error is, uv over the eye viewport
};

// Largest interpolation error of one rectangle (uv0..uv1), over probes x probes points, counting the points whose
// exact sample lies inside the buffer (elsewhere the pixel is black anyway). visible (optional) is set to whether
// any point samples inside the buffer.
MeshError cellInterpolationError(const SampleMapping& exact, const glm::vec4& viewport, const glm::vec2& uv0,
                                 const glm::vec2& uv1, const glm::ivec2& eye_buffer_px, const glm::ivec2& output_px,
                                 int probes, bool* visible = nullptr);

// The same over every cell of a mesh (the largest).
MeshError meshInterpolationError(const SampleMapping& exact, const glm::vec4& viewport, const DistortionMesh& mesh,
                                 const glm::ivec2& eye_buffer_px, const glm::ivec2& output_px, int probes = 8);

// The grid for one eye with its distortion uniforms and viewport (EyeSetup). A cell is visible when any probe point
// samples inside the eye buffer grown by a margin (so a sliver between probes counts) in any channel, without
// timewarp (with timewarp the pass draws every cell: a rotation can bring content into any of them).
DistortionMesh buildDistortionMesh(const DistortionUniforms& u, const glm::vec4& viewport,
                                   const DistortionMeshParams& params = {});

}  // namespace riftlab::render
