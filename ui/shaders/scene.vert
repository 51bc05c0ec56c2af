#version 450
// Scene geometry: world-space position, normal and colour per vertex. A zero
// normal marks unlit geometry (grid lines).
layout(push_constant) uniform Push { mat4 view_proj; vec4 eye; } pc;
layout(location = 0) in vec3 in_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_color;
layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec4 v_color;
layout(location = 2) out vec3 v_world;
void main() {
  gl_Position = pc.view_proj * vec4(in_pos, 1.0);
  v_normal = in_normal;
  v_color = in_color;
  v_world = in_pos;
}
