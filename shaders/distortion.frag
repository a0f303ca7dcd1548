#version 330 core
// Distortion pass, per fragment: three samples of the eye's buffer at the mesh-interpolated points (distortion.vert
// does all the per-point math: llvmpipe is CPU-bound). The buffer's black border (GL_CLAMP_TO_BORDER) blacks out
// everything beyond the lens area and whatever timewarp uncovers, with no per-fragment tests.
uniform sampler2D u_eye_buffer;
in vec2 v_red;
in vec2 v_green;
in vec2 v_blue;
out vec4 o_color;

void main() {
    o_color = vec4(texture(u_eye_buffer, v_red).r, texture(u_eye_buffer, v_green).g, texture(u_eye_buffer, v_blue).b,
                   1.0);
}
