#version 330 core
// Unlit line segments (grids).

layout(location = 0) in vec3 a_position;

uniform mat4 u_model_view_projection;

void main() { gl_Position = u_model_view_projection * vec4(a_position, 1.0); }
