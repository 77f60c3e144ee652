#version 330 core
// Lit meshes: positions and normals to the camera frame, where the lights are fixed.

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;  // inverse transpose of u_model_view's linear part

out vec3 v_position_C;
out vec3 v_normal_C;

void main() {
  vec4 p_C = u_model_view * vec4(a_position, 1.0);
  v_position_C = p_C.xyz;
  v_normal_C = u_normal_matrix * a_normal;
  gl_Position = u_projection * p_C;
}
