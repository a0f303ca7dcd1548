#version 330 core
// Distortion pass, per fragment: three samples of the eye buffer at the mesh-interpolated points, black outside
// the lens area (distorted point beyond the eye's buffer: ScreenCenter +- (0.25, 0.5)) and where timewarp looks
// past the rendered eye buffer. llvmpipe is CPU-bound, so all the per-point math lives in distortion.vert.
uniform sampler2D u_eye_buffer;
uniform vec2 u_screen_center;
uniform vec4 u_viewport;        // the eye's (x, y, w, h) in the eye buffer
in vec4 v_red;
in vec4 v_green;
in vec4 v_blue;
out vec4 o_color;

float channel(vec4 p, int c) {
    bool outside = any(greaterThan(abs(p.xy - u_screen_center), vec2(0.25, 0.5))) ||
                   any(lessThan(p.zw, u_viewport.xy)) || any(greaterThan(p.zw, u_viewport.xy + u_viewport.zw));
    return outside ? 0.0 : texture(u_eye_buffer, p.zw)[c];
}

void main() {
    o_color = vec4(channel(v_red, 0), channel(v_green, 1), channel(v_blue, 2), 1.0);
}
