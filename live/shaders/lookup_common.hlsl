// lookup_common.glsl's bindings in HLSL.
[[vk::binding(0)]] cbuffer Frame { CausticaFrame frame; };
[[vk::binding(1)]] StructuredBuffer<float4> point_normal;
[[vk::binding(2)]] RWStructuredBuffer<float4> values;
struct Count { uint count; };
[[vk::push_constant]] ConstantBuffer<Count> pc;
