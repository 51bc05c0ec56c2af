#version 450
// Instanced scene geometry (the crowd): a mesh in its own space, placed by a
// per-instance affine transform given as three rows, with a per-instance
// colour. Feeds scene.frag exactly as scene.vert does.
layout(push_constant) uniform Push { mat4 view_proj; vec4 eye; } pc;
layout(location = 0) in vec3 in_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_color;  // unused: the instance gives the colour
layout(location = 3) in vec4 row0;
layout(location = 4) in vec4 row1;
layout(location = 5) in vec4 row2;
layout(location = 6) in vec4 inst_color;
layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec4 v_color;
layout(location = 2) out vec3 v_world;
void main() {
  vec4 p = vec4(in_pos, 1.0);
  vec3 world = vec3(dot(row0, p), dot(row1, p), dot(row2, p));
  vec3 n = vec3(dot(row0.xyz, in_normal), dot(row1.xyz, in_normal), dot(row2.xyz, in_normal));
  gl_Position = pc.view_proj * vec4(world, 1.0);
  v_normal = length(n) > 0.0 ? normalize(n) : n;
  v_color = inst_color;
  v_world = world;
}
