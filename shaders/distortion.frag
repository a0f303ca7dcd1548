#version 330 core
// Distortion pass, per fragment: the barrel polynomial and the chroma factors on the exactly interpolated theta,
// (TIMEWARP) the timewarp as a 3x3 matrix on the eye-buffer point, then three samples of the eye's buffer. The
// buffer is clamped to edge and has a 1-px black frame, so whatever falls outside it (beyond the lens area, or
// uncovered by timewarp) is black without per-fragment tests.
uniform sampler2D u_eye_buffer;
uniform vec2 u_lens_center_buf; // lens axis, 0..1 over the eye's buffer
uniform vec2 u_scale_buf;       // distorted normalized radius -> 0..1 over the eye's buffer
uniform vec4 u_k;               // barrel polynomial
uniform vec4 u_chroma;          // red c0 + c1 r^2, blue c2 + c3 r^2
noperspective in vec2 v_theta;
#ifdef TIMEWARP
noperspective in vec3 v_warp_lens;
noperspective in vec3 v_warp_x;
noperspective in vec3 v_warp_y;
#endif
out vec4 o_color;

void main() {
    float r2 = dot(v_theta, v_theta);
    vec2 t = v_theta * (u_k.x + r2 * (u_k.y + r2 * (u_k.z + r2 * u_k.w))) * u_scale_buf;  // green, from the lens axis
    float k_red = u_chroma.x + u_chroma.y * r2;
    float k_blue = u_chroma.z + u_chroma.w * r2;
#ifdef TIMEWARP
    // Each channel's point is lens + k t, so G (point, 1) = G (lens, 1) + k G (t, 0).
    vec3 b = v_warp_x * t.x + v_warp_y * t.y;
    vec3 q_red = v_warp_lens + k_red * b;
    vec3 q_green = v_warp_lens + b;
    vec3 q_blue = v_warp_lens + k_blue * b;
    // Directions that leave the front are pushed far outside the buffer (black).
    vec2 red = q_red.z > 1e-6 ? q_red.xy / q_red.z : vec2(-10.0);
    vec2 green = q_green.z > 1e-6 ? q_green.xy / q_green.z : vec2(-10.0);
    vec2 blue = q_blue.z > 1e-6 ? q_blue.xy / q_blue.z : vec2(-10.0);
#else
    vec2 red = u_lens_center_buf + k_red * t;
    vec2 green = u_lens_center_buf + t;
    vec2 blue = u_lens_center_buf + k_blue * t;
#endif
    o_color = vec4(texture(u_eye_buffer, red).r, texture(u_eye_buffer, green).g, texture(u_eye_buffer, blue).b, 1.0);
}
