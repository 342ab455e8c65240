// Caustica: the vdb volume sampler in HLSL (the code is caustica_bricks.inc's, shared with GLSL).
#include "caustica_hlsl.inc"
#include "caustica_bricks.inc"
