#version 450
// The caster's depth seen from the light (orthographic along -L over its bounding sphere): the
// receivers' shadow map for mesh casters.
#include "scene.glsl"
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
void main() { gl_Position = scene.light_view_projection * vec4(position, 1.0); }
