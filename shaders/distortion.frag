#version 330 core
// Distortion pass (SDK 0.2.x FinishScene1 formula, dk1-reference.md section 4) with chromatic aberration correction
// and rotational timewarp. Coordinates: tc normalized over the whole side-by-side output, y up; the eye buffer uses
// the same normalized layout. Must match render/stereo_math.cpp (distortedSample, timewarpSample), which the tests use.
uniform sampler2D u_eye_buffer;
uniform vec2 u_output_size;     // px
uniform vec2 u_lens_center;
uniform vec2 u_screen_center;
uniform vec2 u_scale;
uniform vec2 u_scale_in;
uniform vec4 u_k;               // barrel polynomial
uniform vec4 u_chroma;          // red c0 + c1 r^2, blue c2 + c3 r^2
uniform vec4 u_viewport;        // the eye's (x, y, w, h) in the eye buffer
uniform vec3 u_projection;      // (P00, P11, lens centre offset in NDC x) of the eye's projection
uniform int u_timewarp;         // 0 off, 1 on
uniform mat3 u_warp_start;      // render_head_from_display_head at the first scan line (top)
uniform mat3 u_warp_end;        // ... at the last scan line (bottom)
out vec4 o_color;

// Timewarp: the eye-buffer point seen along the displayed direction, in the frame as it was rendered.
bool warp(vec2 sp, float scan_fraction, out vec2 warped) {
    if (u_timewarp == 0) {
        warped = sp;
        return true;
    }
    vec2 ndc = (sp - u_viewport.xy) / u_viewport.zw * 2.0 - 1.0;
    vec3 dir = vec3((ndc.x - u_projection.z) / u_projection.x, ndc.y / u_projection.y, -1.0);
    vec3 d = mix(u_warp_start * dir, u_warp_end * dir, scan_fraction);
    if (d.z > -1e-6) return false;
    vec2 ndc_r = vec2(u_projection.x * d.x / -d.z + u_projection.z, u_projection.y * d.y / -d.z);
    warped = u_viewport.xy + (ndc_r * 0.5 + 0.5) * u_viewport.zw;
    return true;
}

float channel(vec2 sp, float scan_fraction, int c) {
    if (any(greaterThan(abs(sp - u_screen_center), vec2(0.25, 0.5)))) return 0.0;
    vec2 w;
    if (!warp(sp, scan_fraction, w)) return 0.0;
    if (any(lessThan(w, u_viewport.xy)) || any(greaterThan(w, u_viewport.xy + u_viewport.zw))) return 0.0;
    return texture(u_eye_buffer, w)[c];
}

void main() {
    vec2 tc = gl_FragCoord.xy / u_output_size;
    float scan_fraction = 1.0 - tc.y;  // DK1: the top row is scanned first
    vec2 theta = (tc - u_lens_center) * u_scale_in;
    float r2 = dot(theta, theta);
    vec2 theta1 = theta * (u_k.x + r2 * (u_k.y + r2 * (u_k.z + r2 * u_k.w)));
    vec2 sample_green = u_lens_center + u_scale * theta1;
    vec2 sample_red = u_lens_center + u_scale * theta1 * (u_chroma.x + u_chroma.y * r2);
    vec2 sample_blue = u_lens_center + u_scale * theta1 * (u_chroma.z + u_chroma.w * r2);
    o_color = vec4(channel(sample_red, scan_fraction, 0), channel(sample_green, scan_fraction, 1),
                   channel(sample_blue, scan_fraction, 2), 1.0);
}
