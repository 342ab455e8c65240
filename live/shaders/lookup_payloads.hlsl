// lookup_payloads.comp's twin in HLSL (compiled once each with -DCAUSTICA_SPARSE, _SHELLS or _WAVEFRONT).
[[vk::binding(5)]] StructuredBuffer<uint> words;
[[vk::binding(7)]] StructuredBuffer<uint> table_words;
uint cb_word(uint index) { return words[index]; }
uint caustica_shell_word(uint index) { return table_words[index]; }
#if !defined(CAUSTICA_WAVEFRONT)
#include "caustica_bricks.hlsl"
#endif
#include "caustica_lookup.hlsl"
#include "lookup_common.hlsl"

[numthreads(64, 1, 1)] void main(uint3 id : SV_DispatchThreadID) {
  if (id.x >= pc.count) return;
  values[id.x] = float4(caustica_lookup(frame, point_normal[2u * id.x].xyz, point_normal[2u * id.x + 1u].xyz), 0.0);
}
