#version 450
// The rasterised light map of a wavefront frame (caustic mapping, as engines draw it): each beam's
// footprint on the receiver drawn as a triangle carrying its flux density into a 4x multisampled
// target, summed by additive blending; footprints under a quarter pixel (one sample's area, which
// may hold no sample) drawn as one point carrying their flux, so that none is lost between
// samples. Vertices are pulled from beam_splat.comp's records (no vertex buffer): triangles, 3 a
// beam (mode 0), or points, 1 a beam (mode 1); the receiver is the live parameters' (common.glsl,
// hitReceiver() of receiver.glsl). The exact splat is beam_splat.comp; raster_pass.h draws this.
#include "common.glsl"
struct Beam {
  vec4 x[3];  // exit points (w unused)
  vec4 w[3];  // unit directions
  vec4 flux;  // xyz: Phi (world units)
};
layout(std430, binding = 2) readonly buffer Beams { Beam beams[]; };
layout(push_constant) uniform Mode { uint points; } mode;
layout(location = 0) flat out vec3 density;
#include "receiver.glsl"

void main() {
  const uint beam = mode.points != 0u ? uint(gl_VertexIndex) : uint(gl_VertexIndex) / 3u;
  const uint corner = uint(gl_VertexIndex) % 3u;
  const Beam b = beams[beam];
  const float res = P.plane_normal.w, pixel = 2.0 * P.plane_centre.w / res;
  gl_PointSize = 1.0;
  gl_Position = vec4(-4.0, -4.0, 0.0, 1.0);  // outside the clip volume: nothing drawn
  density = vec3(0.0);
  // waveBeamFootprint(): all three rays on the plane's front, none grazing it far outside.
  vec2 p[3];
  for (int c = 0; c < 3; ++c) {
    Ray r;
    r.origin = vec4(b.x[c].xyz, uintBitsToFloat(1u));
    r.dir = b.w[c];
    r.T = vec4(1.0);
    const vec4 h = hitReceiver(r);
    if (!(h.w > 0.0 && h.x > -res && h.x < 2.0 * res && h.y > -res && h.y < 2.0 * res)) return;
    p[c] = h.xy;
  }
  const float area = 0.5 * abs((p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y));  // pixels
  const bool small = !(area >= 0.25);  // under one sample's share of a pixel
  if (small != (mode.points != 0u)) return;  // each beam in one of the two draws
  // Framebuffer pixel (i, j) is the map's texel (i, j): NDC = 2 x / res - 1 on both axes (y down).
  // A point: a 1-pixel square, which covers exactly one sample of each kind of the 4x pattern
  // wherever it lies, so its flux is kept whole. A footprint inside one pixel goes to that pixel
  // (the point at its centre), as the exact splat puts it; one across pixel edges is shared among
  // the up to four pixels the square at its centroid overlaps, a quarter at a time.
  const vec2 lo = floor(min(p[0], min(p[1], p[2]))), hi = floor(max(p[0], max(p[1], p[2])));
  const vec2 mid = (p[0] + p[1] + p[2]) / 3.0;
  const vec2 at = !small ? p[corner] : lo == hi ? lo + 0.5 : mid;
  gl_Position = vec4(2.0 * at / res - 1.0, 0.0, 1.0);
  density = small ? b.flux.xyz / (pixel * pixel) : b.flux.xyz / (area * pixel * pixel);
}
