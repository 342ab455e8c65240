#version 450
// A floor or wall lit per pixel: direct light (shadowed by the analytic caster) plus the caustic
// from caustica_lookup, shaded exactly as `caustica view` shades its floor (tools/cmd_view.cpp).
// Compiled once per asset kind (-DCAUSTICA_GRID, _SPARSE, _SHELLS, _WAVEFRONT), and once for
// light maps (-DCAUSTICA_LIGHT_MAPS: wavefront assets through the frame's texel means).
#include "scene.glsl"
#if defined(CAUSTICA_LIGHT_MAPS)
// The header (res, planes), each plane's square (centre, extent; right; up) and its texels (rgb,
// rows from the top), as the renderer lays them out (viewer_renderer.cpp, uploadAsset).
layout(std430, set = 0, binding = 5) readonly buffer LightMaps { float light_map[]; };
vec3 lightMapTexel(uint first, int res, ivec2 t) {
  t = clamp(t, ivec2(0), ivec2(res - 1));
  const uint k = first + 3u * uint(t.y * res + t.x);
  return vec3(light_map[k], light_map[k + 1u], light_map[k + 2u]);
}
// The caustic at q (normal n) from the map of the plane q lies on: bilinear between texel centres.
vec3 caustic_from_light_maps(vec3 q, vec3 n) {
  const int res = int(light_map[0]), planes = int(light_map[1]);
  for (int p = 0; p < planes; ++p) {
    const uint h = 4u + 12u * uint(p);
    const vec3 c = vec3(light_map[h], light_map[h + 1u], light_map[h + 2u]);
    const float extent = light_map[h + 3u];
    const vec3 right = vec3(light_map[h + 4u], light_map[h + 5u], light_map[h + 6u]);
    const vec3 up = vec3(light_map[h + 8u], light_map[h + 9u], light_map[h + 10u]);
    const vec3 normal = cross(right, up);
    if (dot(n, normal) < 0.5 || abs(dot(q - c, normal)) > 1e-3 * extent) continue;  // not this plane
    const vec2 st = vec2(dot(q - c, right), dot(q - c, up)) / extent;  // [-1, 1]^2 on the square
    if (any(greaterThan(abs(st), vec2(1.0)))) return vec3(0.0);
    const vec2 x = vec2(st.x + 1.0, 1.0 - st.y) * 0.5 * float(res) - 0.5;  // texel centres on integers
    const ivec2 i = ivec2(floor(x));
    const vec2 f = x - vec2(i);
    const uint first = 4u + 12u * uint(planes) + 3u * uint(res * res) * uint(p);
    return mix(mix(lightMapTexel(first, res, i), lightMapTexel(first, res, i + ivec2(1, 0)), f.x),
               mix(lightMapTexel(first, res, i + ivec2(0, 1)), lightMapTexel(first, res, i + ivec2(1, 1)), f.x), f.y);
  }
  return vec3(0.0);
}
#elif defined(CAUSTICA_GRID)
// The frame's three light samples' textures (the renderer points these at them each frame),
// picked by slot with constant indices only: no descriptor-indexing feature needed.
layout(set = 0, binding = 2) uniform texture3D rgb_of_slot[3];
layout(set = 0, binding = 3) uniform texture3D dir_of_slot[3];
layout(set = 0, binding = 4) uniform sampler trilinear;
void caustica_grid_fetch(uint slot, uint light_sample, vec3 uvw, out vec3 rgb, out vec3 dir) {
  if (slot == 0u) {
    rgb = textureLod(sampler3D(rgb_of_slot[0], trilinear), uvw, 0.0).rgb;
    dir = textureLod(sampler3D(dir_of_slot[0], trilinear), uvw, 0.0).rgb;
  } else if (slot == 1u) {
    rgb = textureLod(sampler3D(rgb_of_slot[1], trilinear), uvw, 0.0).rgb;
    dir = textureLod(sampler3D(dir_of_slot[1], trilinear), uvw, 0.0).rgb;
  } else {
    rgb = textureLod(sampler3D(rgb_of_slot[2], trilinear), uvw, 0.0).rgb;
    dir = textureLod(sampler3D(dir_of_slot[2], trilinear), uvw, 0.0).rgb;
  }
}
#else
layout(std430, set = 0, binding = 5) readonly buffer Payloads { uint payload_words[]; };
layout(std430, set = 0, binding = 6) readonly buffer Tables { uint table_words[]; };
uint cb_word(uint index) { return payload_words[index]; }
uint caustica_shell_word(uint index) { return table_words[index]; }
#if !defined(CAUSTICA_WAVEFRONT)
#include "caustica_bricks.glsl"
#endif
#endif
#if !defined(CAUSTICA_LIGHT_MAPS)
#include "caustica_lookup.glsl"
layout(std140, set = 0, binding = 1) uniform Frame { CausticaFrame frame; };
#endif

layout(set = 0, binding = 7) uniform sampler2D shadow_map;

layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;
layout(location = 0) out vec4 colour;

// How much of the direct light reaches q: the analytic ball's exact shadow (as `caustica view`
// casts it), else the shadow map's 3 x 3 percentage-closer filter.
float visibility(vec3 q, vec3 l) {
  if (scene.sphere.w > 0.0) {
    const vec3 oc = q - scene.sphere.xyz;
    const float b = dot(oc, l), c = dot(oc, oc) - scene.sphere.w * scene.sphere.w;
    return b * b - c > 0.0 && -b + sqrt(b * b - c) > 0.0 ? 0.0 : 1.0;
  }
  const vec4 clip = scene.light_view_projection * vec4(q, 1.0);
  const vec3 ndc = clip.xyz / clip.w;
  const vec2 uv = ndc.xy * 0.5 + 0.5;
  if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z > 1.0) return 1.0;
  const vec2 texel = 1.0 / vec2(textureSize(shadow_map, 0));
  float lit = 0.0;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) lit += ndc.z <= textureLod(shadow_map, uv + vec2(x, y) * texel, 0.0).r + 0.002 ? 1.0 : 0.0;
  return lit / 9.0;
}

void main() {
  const vec3 n = normalize(world_normal);
  // The checker of the floor's plane (walls: the two axes in theirs).
  const vec3 a = abs(n);
  const vec2 uv = a.y > 0.5 ? world_position.xz : a.x > 0.5 ? world_position.zy : world_position.xy;
  const ivec2 cell = ivec2(floor(uv / scene.floor_info.x));
  const vec3 albedo = ((cell.x + cell.y) & 1) != 0 ? vec3(0.75) : vec3(0.35);
  const vec3 l = scene.light.xyz;
  const float direct = visibility(world_position, l) * max(0.0, dot(n, l));
#if defined(CAUSTICA_LIGHT_MAPS)
  const vec3 caustic = caustic_from_light_maps(world_position, n);
#else
  const vec3 caustic = caustica_lookup(frame, world_position, n);
#endif
  colour = vec4(albedo / 3.14159265 * (vec3(direct) + caustic) * 2.5 + 0.08 * albedo, 1.0);
}
