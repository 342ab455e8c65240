// The bindings of the GPU lookup passes (vulkan_lookup.cpp): what an engine's shader binds to
// call caustica_lookup (runtime/shaders/caustica_lookup.glsl), plus the test's points and results.
layout(local_size_x = 64) in;
layout(std140, binding = 0) uniform Frame { CausticaFrame frame; };
layout(std430, binding = 1) readonly buffer Points { vec4 point_normal[]; };  // p, n per point
layout(std430, binding = 2) writeonly buffer Values { vec4 values[]; };
layout(push_constant) uniform Count { uint count; };
