#version 330 core
// Distortion pass: one quad per eye covering the eye's viewport; positions in NDC of that viewport.
layout(location = 0) in vec2 a_position_ndc;
void main() {
    gl_Position = vec4(a_position_ndc, 0.0, 1.0);
}
