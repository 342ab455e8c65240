// frame_layout.comp's twin in HLSL: every member of the constant-buffer CausticaFrame, raw.
#define CAUSTICA_GRID
void caustica_grid_fetch(uint slot, uint light_sample, float3 uvw, out float3 rgb, out float3 dir) { rgb = dir = float3(0, 0, 0); }
#include "caustica_lookup.hlsl"
[[vk::binding(0)]] cbuffer Frame { CausticaFrame frame; };
[[vk::binding(2)]] RWStructuredBuffer<uint4> words;

[numthreads(1, 1, 1)] void main() {
  uint at = 0u;
  words[at++] = frame.info;
  words[at++] = frame.samples;
  words[at++] = asuint(frame.weight);
  words[at++] = asuint(frame.lattice);
  for (uint k = 0u; k < 9u; ++k) words[at++] = asuint(frame.volume_from_world[k]);
  for (uint k = 0u; k < 3u; ++k) words[at++] = asuint(frame.offset[k]);
  for (uint k = 0u; k < 9u; ++k) words[at++] = asuint(frame.normal_from_world[k]);
  words[at++] = frame.base;
}
