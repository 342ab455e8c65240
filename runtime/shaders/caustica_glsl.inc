// The GLSL side of the shaders written once for GLSL and HLSL (caustica_*.inc): the intrinsics
// under neutral names.
#ifndef CAUSTICA_GLSL_INC
#define CAUSTICA_GLSL_INC
float caustica_half_to_float(uint h) { return unpackHalf2x16(h).x; }
#define CAUSTICA_CONST_UINT const uint
#define CAUSTICA_BITS_TO_FLOAT(x) uintBitsToFloat(x)
#define CAUSTICA_HALF_TO_FLOAT(x) caustica_half_to_float(x)
#define CAUSTICA_POPCOUNT(x) uint(bitCount(x))
#define CAUSTICA_MIX(a, b, t) mix(a, b, t)
#endif
