// The HLSL side of the shaders written once for GLSL and HLSL (caustica_*.inc): GLSL's vector
// type names as macros (they stay defined for the including shader) and the intrinsics under
// neutral names.
#ifndef CAUSTICA_HLSL_INC
#define CAUSTICA_HLSL_INC
#define vec2 float2
#define vec3 float3
#define vec4 float4
#define uvec2 uint2
#define uvec3 uint3
#define uvec4 uint4
#define ivec3 int3
#define CAUSTICA_CONST_UINT static const uint
#define CAUSTICA_BITS_TO_FLOAT(x) asfloat(x)
#define CAUSTICA_HALF_TO_FLOAT(x) f16tof32(x)
#define CAUSTICA_POPCOUNT(x) countbits(x)
#define CAUSTICA_MIX(a, b, t) lerp(a, b, t)
#endif
