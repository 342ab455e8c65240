// Caustica: the vdb volume sampler in GLSL (the code is caustica_bricks.inc's, shared with HLSL).
#include "caustica_glsl.inc"
#include "caustica_bricks.inc"
