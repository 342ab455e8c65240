// The viewer's per-frame uniforms (vulkan_viewer.cpp's SceneUniforms, std140).
layout(std140, set = 0, binding = 0) uniform Scene {
  mat4 view_projection;
  mat4 light_view_projection;  // the shadow map's (mesh casters)
  vec4 eye;          // xyz
  vec4 light;        // xyz: unit, towards the light (world, y up)
  vec4 sphere;       // xyz centre, w radius: the analytic caster's exact shadow (w = 0: the shadow map)
  vec4 floor_info;   // x: checker size, y: floor height
} scene;

// caustica view's sky (tools/cmd_view.cpp).
vec3 sky(vec3 d) { return mix(vec3(0.9, 0.9, 0.85), vec3(0.35, 0.55, 0.9), 0.5 * (d.y + 1.0)); }
