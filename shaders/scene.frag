#version 330 core
// Scene pass: baked colours (llvmpipe is CPU-bound: no per-fragment lighting); FLAT as in scene.vert.
#ifdef FLAT
flat in vec3 v_color;
#else
in vec3 v_color;
#endif
out vec4 o_color;
void main() {
    o_color = vec4(v_color, 1.0);
}
