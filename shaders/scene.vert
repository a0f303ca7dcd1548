#version 330 core
// Scene pass: world-space positions with baked colours, one clip_from_world matrix per eye.
layout(location = 0) in vec3 a_position_world;
layout(location = 1) in vec3 a_color;
uniform mat4 u_clip_from_world;
out vec3 v_color;
void main() {
    v_color = a_color;
    gl_Position = u_clip_from_world * vec4(a_position_world, 1.0);
}
