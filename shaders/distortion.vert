#version 330 core
// Distortion pass, per vertex of the cover triangles (render/lens_area.hpp: each under a scissor band, its sides on
// or outside the lens area). The lens mapping is not interpolated (a per-vertex barrel mapping needs ~2000 cells per
// eye to stay within half a pixel): the vertices carry only quantities that are affine over the output, so the
// rasterizer interpolates them exactly, and distortion.frag does the rest per fragment.
// Formula: SDK 0.2.x FinishScene1 (dk1-reference.md section 4). Coordinates: tc normalized over the whole
// side-by-side output, y up. Must match render/stereo_math.cpp (distortionPassSample), which the tests use. With
// TIMEWARP defined (a second program from the same files) the vertices also carry the scan-line blend of the
// timewarp matrices. Every output is noperspective: w is 1, so the values are the same, and llvmpipe then skips
// the per-pixel 1/w (distortion pass -5 to -12 %, with timewarp -13 %).
layout(location = 0) in vec2 a_px;   // output px, y up
uniform vec2 u_output_px;       // the output's size, px
uniform vec4 u_ndc_from_px;     // ndc = a_px * xy + zw for the pass's GL viewport
uniform vec2 u_lens_center;     // lens axis, normalized output coordinates
uniform vec2 u_scale_in;        // output units -> the polynomial's normalized radius
noperspective out vec2 v_theta;      // normalized lens-space point (affine in tc)
#ifdef TIMEWARP
uniform vec2 u_lens_center_buf; // lens axis, 0..1 over the eye's buffer
uniform mat3 u_warp_start;      // timewarpBufferMatrix at the first scan line (top)
uniform mat3 u_warp_end;        // ... at the last scan line (bottom)
noperspective out vec3 v_warp_lens;  // G (lens centre, 1), G = the blend for this scan line (linear in tc.y)
noperspective out vec3 v_warp_x;     // G's first column
noperspective out vec3 v_warp_y;     // G's second column
#endif

void main() {
    vec2 tc = a_px / u_output_px;
    v_theta = (tc - u_lens_center) * u_scale_in;
#ifdef TIMEWARP
    float scan_fraction = 1.0 - tc.y;  // DK1: the top row is scanned first
    mat3 g = u_warp_start + (u_warp_end - u_warp_start) * scan_fraction;
    v_warp_lens = g * vec3(u_lens_center_buf, 1.0);
    v_warp_x = g[0];
    v_warp_y = g[1];
#endif
    gl_Position = vec4(a_px * u_ndc_from_px.xy + u_ndc_from_px.zw, 0.0, 1.0);
}
