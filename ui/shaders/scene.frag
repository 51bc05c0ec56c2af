#version 450
// Key light from the upper front plus a sky/ground hemisphere term and a rim,
// enough to read limb orientation; grid lines fade with distance.
layout(push_constant) uniform Push { mat4 view_proj; vec4 eye; } pc;
layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec4 v_color;
layout(location = 2) in vec3 v_world;
layout(location = 0) out vec4 out_color;
void main() {
  float len = length(v_normal);
  if (len < 0.5) {
    float d = length(v_world - pc.eye.xyz);
    float fade = clamp(1.0 - d / 40.0, 0.0, 1.0);
    out_color = vec4(v_color.rgb, v_color.a * fade);
    return;
  }
  vec3 n = v_normal / len;
  vec3 key = normalize(vec3(0.4, 0.8, 0.5));
  vec3 view = normalize(pc.eye.xyz - v_world);
  float diffuse = max(dot(n, key), 0.0);
  float hemi = 0.5 + 0.5 * n.y;
  float rim = pow(1.0 - max(dot(n, view), 0.0), 3.0);
  vec3 h = normalize(key + view);
  float spec = pow(max(dot(n, h), 0.0), 32.0) * 0.25;
  vec3 c = v_color.rgb * (0.25 + 0.25 * hemi + 0.65 * diffuse) + vec3(spec) + 0.15 * rim;
  out_color = vec4(c, v_color.a);
}
