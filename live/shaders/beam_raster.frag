#version 450
// Each covered pixel (its centre inside the footprint, or the point's pixel) adds the beam's flux
// density: E/E0 (beam_raster.vert).
layout(location = 0) flat in vec3 density;
layout(location = 0) out vec4 colour;
void main() { colour = vec4(density, 0.0); }
