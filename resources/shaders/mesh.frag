#version 330 core
// Blinn-Phong with a key light (upper right, behind the viewer) and a dimmer fill light from
// the left, both fixed to the camera so every view is lit the same way.

in vec3 v_position_C;
in vec3 v_normal_C;

uniform vec4 u_color;
uniform int u_lit;

out vec4 frag_color;

const vec3 kKeyDirection = vec3(0.45, 0.55, 0.70);   // towards the light, camera frame
const vec3 kFillDirection = vec3(-0.70, -0.15, 0.70);
const float kAmbient = 0.30;
const float kKey = 0.62;
const float kFill = 0.22;
const float kSpecular = 0.30;
const float kShininess = 48.0;

float blinnPhongSpecular(vec3 n, vec3 l, vec3 v) {
  vec3 h = normalize(l + v);
  return pow(max(dot(n, h), 0.0), kShininess);
}

void main() {
  if (u_lit == 0) {
    frag_color = u_color;
    return;
  }
  vec3 n = normalize(v_normal_C);
  // Back faces show through translucent meshes: light them as seen.
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(-v_position_C);
  vec3 key = normalize(kKeyDirection);
  vec3 fill = normalize(kFillDirection);
  float diffuse = kAmbient + kKey * max(dot(n, key), 0.0) + kFill * max(dot(n, fill), 0.0);
  float specular = kSpecular * blinnPhongSpecular(n, key, v) +
                   0.5 * kSpecular * blinnPhongSpecular(n, fill, v);
  vec3 color = u_color.rgb * diffuse + vec3(specular);
  frag_color = vec4(min(color, vec3(1.0)), u_color.a);
}
