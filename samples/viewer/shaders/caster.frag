#version 450
// The caster as simple glass: the sky's Fresnel reflection over a tinted, see-through body.
#include "scene.glsl"
layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;
layout(location = 0) out vec4 colour;
void main() {
  vec3 n = normalize(world_normal);
  const vec3 v = normalize(world_position - scene.eye.xyz);
  if (dot(n, v) > 0.0) n = -n;
  const float c = clamp(-dot(n, v), 0.0, 1.0);
  const float F = 0.04 + 0.96 * pow(1.0 - c, 5.0);  // Schlick, n = 1.5
  const vec3 body = vec3(0.55, 0.7, 0.75) * (0.35 + 0.65 * max(0.0, dot(n, scene.light.xyz)));
  colour = vec4(F * sky(reflect(v, n)) + (1.0 - F) * body, 0.25 + 0.75 * F);
}
