// Caustica: the runtime's GPU lookup in GLSL. The code, and what to define before including this
// file, is caustica_lookup.inc's (shared with HLSL).
#include "caustica_glsl.inc"
#include "caustica_lookup.inc"
