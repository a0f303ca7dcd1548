#include "render/distortion_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat2x2.hpp>

namespace riftlab::render {

namespace {

// Output coordinate (normalized over the whole output) of uv over the eye viewport.
glm::vec2 outputCoord(const glm::vec4& viewport, const glm::vec2& uv) {
    return glm::vec2(viewport.x, viewport.y) + uv * glm::vec2(viewport.z, viewport.w);
}

bool insideUnit(const glm::vec2& p) { return p.x >= 0.0f && p.x <= 1.0f && p.y >= 0.0f && p.y <= 1.0f; }

}  // namespace

DistortionMesh distortionGrid(int columns, int rows) {
    columns = std::max(1, columns);
    rows = std::max(1, rows);
    DistortionMesh mesh;
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < columns; ++i) {
            mesh.cells.push_back({{static_cast<float>(i) / columns, static_cast<float>(j) / rows},
                                  {static_cast<float>(i + 1) / columns, static_cast<float>(j + 1) / rows}});
        }
    }
    return mesh;
}

std::array<SampleMapping, 3> distortionMappings(const DistortionUniforms& u, const glm::vec4& viewport) {
    std::array<SampleMapping, 3> m;
    for (int c = 0; c < 3; ++c) {
        m[c] = [u, viewport, c](const glm::vec2& tc) -> std::optional<glm::vec2> {
            return (distortedSampleUnclamped(u, tc, c) - glm::vec2(viewport.x, viewport.y)) /
                   glm::vec2(viewport.z, viewport.w);
        };
    }
    return m;
}

MeshError cellInterpolationError(const SampleMapping& exact, const glm::vec4& viewport, const glm::vec2& uv0,
                                 const glm::vec2& uv1, const glm::ivec2& eye_buffer_px, const glm::ivec2& output_px,
                                 int probes) {
    probes = std::max(2, probes);
    const glm::vec2 buf(static_cast<float>(eye_buffer_px.x), static_cast<float>(eye_buffer_px.y));
    // Output px per unit of uv over the eye viewport.
    const glm::vec2 out(viewport.z * static_cast<float>(output_px.x), viewport.w * static_cast<float>(output_px.y));
    const auto at = [&](const glm::vec2& uv) { return exact(outputCoord(viewport, uv)); };
    MeshError worst;
    // Corners as the vertex shader computes them; triangles (v00, v10, v11) for s >= t and (v00, v11, v01).
    const auto v00 = at(uv0), v10 = at({uv1.x, uv0.y}), v01 = at({uv0.x, uv1.y}), v11 = at(uv1);
    const bool corners = v00 && v10 && v01 && v11;  // a corner behind the eye: no mesh follows that (timewarp)
    for (int b = 0; b <= probes; ++b) {
        for (int a = 0; a <= probes; ++a) {
            const float s = static_cast<float>(a) / probes, t = static_cast<float>(b) / probes;
            const glm::vec2 uv = uv0 + glm::vec2(s, t) * (uv1 - uv0);
            const auto e = at(uv);
            if (!e || !insideUnit(*e)) continue;
            if (!corners) continue;
            const glm::vec2 m =
                s >= t ? *v00 + s * (*v10 - *v00) + t * (*v11 - *v10) : *v00 + t * (*v01 - *v00) + s * (*v11 - *v01);
            const glm::vec2 d_buf = (m - *e) * buf;
            // Local Jacobian d(sample px) / d(output px) by central differences; its inverse carries the sample
            // error back to the output.
            const float h = 1e-3f;
            const auto px = at(uv + glm::vec2(h, 0.0f)), mx = at(uv - glm::vec2(h, 0.0f)),
                       py = at(uv + glm::vec2(0.0f, h)), my = at(uv - glm::vec2(0.0f, h));
            double out_err = 0.0;
            if (px && mx && py && my) {
                const glm::mat2 jac((*px - *mx) * buf / (2.0f * h * out.x), (*py - *my) * buf / (2.0f * h * out.y));
                out_err = glm::length(glm::inverse(jac) * d_buf);
            }
            worst.buffer_px = std::max(worst.buffer_px, static_cast<double>(glm::length(d_buf)));
            if (out_err > worst.output_px) {
                worst.output_px = out_err;
                worst.worst_uv = uv;
            }
        }
    }
    return worst;
}

MeshError meshInterpolationError(const SampleMapping& exact, const glm::vec4& viewport, const DistortionMesh& mesh,
                                 const glm::ivec2& eye_buffer_px, const glm::ivec2& output_px, int probes) {
    MeshError worst;
    for (const DistortionMesh::Cell& c : mesh.cells) {
        const MeshError e = cellInterpolationError(exact, viewport, c.uv0, c.uv1, eye_buffer_px, output_px, probes);
        worst.buffer_px = std::max(worst.buffer_px, e.buffer_px);
        if (e.output_px > worst.output_px) {
            worst.output_px = e.output_px;
            worst.worst_uv = e.worst_uv;
        }
    }
    return worst;
}

}  // namespace riftlab::render
