#version 330 core
// Scene pass: world-space positions with baked colours, one clip_from_world matrix per eye. With FLAT defined (a
// second program from the same files) the colour is not interpolated: everything but the walls' gradient has one
// colour per triangle, and llvmpipe then skips the per-pixel interpolation (scene pass about -18 %).
layout(location = 0) in vec3 a_position_world;
layout(location = 1) in vec3 a_color;
uniform mat4 u_clip_from_world;
#ifdef FLAT
flat out vec3 v_color;
#else
out vec3 v_color;
#endif
void main() {
    v_color = a_color;
    gl_Position = u_clip_from_world * vec4(a_position_world, 1.0);
}
