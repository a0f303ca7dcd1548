#version 330 core
// Scene pass: flat colours (llvmpipe is CPU-bound: no per-fragment lighting).
in vec3 v_color;
out vec4 o_color;
void main() {
    o_color = vec4(v_color, 1.0);
}
