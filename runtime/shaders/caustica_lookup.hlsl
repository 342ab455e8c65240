// Caustica: the runtime's GPU lookup in HLSL, for engines that write HLSL (glslc -x hlsl or DXC
// compile it to SPIR-V). The code, and what to define before including this file, is
// caustica_lookup.inc's (shared with GLSL); in HLSL write float3 where it says vec3.
#include "caustica_hlsl.inc"
#include "caustica_lookup.inc"
