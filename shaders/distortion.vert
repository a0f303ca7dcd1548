#version 330 core
// Distortion pass as a mesh (as the SDK 0.3+ does): a grid over each eye's viewport whose vertices carry the
// barrel-distorted, chroma-corrected and timewarped eye-buffer coordinates, so the fragment shader only samples.
// Formula: SDK 0.2.x FinishScene1 (dk1-reference.md section 4). Coordinates: tc normalized over the whole
// side-by-side output, y up; the eye buffer uses the same normalized layout. Must match render/stereo_math.cpp
// (distortedSample, timewarpSample), which the tests use.
layout(location = 0) in vec2 a_uv;   // 0..1 over the eye viewport
uniform vec2 u_lens_center;
uniform vec2 u_scale;
uniform vec2 u_scale_in;
uniform vec4 u_k;               // barrel polynomial
uniform vec4 u_chroma;          // red c0 + c1 r^2, blue c2 + c3 r^2
uniform vec4 u_viewport;        // the eye's (x, y, w, h), in the output and in the eye buffer
uniform vec3 u_projection;      // (P00, P11, lens centre offset in NDC x) of the eye's projection
uniform int u_timewarp;         // 0 off, 1 on
uniform mat3 u_warp_start;      // render_head_from_display_head at the first scan line (top)
uniform mat3 u_warp_end;        // ... at the last scan line (bottom)
// Per channel: the point to sample after timewarp, in the eye's own buffer (0..1; outside it the black border
// shows, which is also where the lens area ends: ScreenCenter +- (0.25, 0.5) of the SDK formula).
out vec2 v_red;
out vec2 v_green;
out vec2 v_blue;

// Timewarp: the eye-buffer point seen along the displayed direction, in the frame as it was rendered. Directions
// that leave the front are pushed far outside the buffer (black).
vec2 warp(vec2 sp, float scan_fraction) {
    if (u_timewarp == 0) return sp;
    vec2 ndc = (sp - u_viewport.xy) / u_viewport.zw * 2.0 - 1.0;
    vec3 dir = vec3((ndc.x - u_projection.z) / u_projection.x, ndc.y / u_projection.y, -1.0);
    vec3 d = mix(u_warp_start * dir, u_warp_end * dir, scan_fraction);
    if (d.z > -1e-6) return vec2(-10.0);
    vec2 ndc_r = vec2(u_projection.x * d.x / -d.z + u_projection.z, u_projection.y * d.y / -d.z);
    return u_viewport.xy + (ndc_r * 0.5 + 0.5) * u_viewport.zw;
}

void main() {
    vec2 tc = u_viewport.xy + a_uv * u_viewport.zw;
    float scan_fraction = 1.0 - tc.y;  // DK1: the top row is scanned first
    vec2 theta = (tc - u_lens_center) * u_scale_in;
    float r2 = dot(theta, theta);
    vec2 theta1 = theta * (u_k.x + r2 * (u_k.y + r2 * (u_k.z + r2 * u_k.w)));
    vec2 green = u_lens_center + u_scale * theta1;
    vec2 red = u_lens_center + u_scale * theta1 * (u_chroma.x + u_chroma.y * r2);
    vec2 blue = u_lens_center + u_scale * theta1 * (u_chroma.z + u_chroma.w * r2);
    v_red = (warp(red, scan_fraction) - u_viewport.xy) / u_viewport.zw;
    v_green = (warp(green, scan_fraction) - u_viewport.xy) / u_viewport.zw;
    v_blue = (warp(blue, scan_fraction) - u_viewport.xy) / u_viewport.zw;
    gl_Position = vec4(a_uv * 2.0 - 1.0, 0.0, 1.0);
}
