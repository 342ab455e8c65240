#version 450
// The beams in a medium drawn (paper 001's way: each volume rasterised, its fragments integrating
// along their view rays): each beam's screen footprint (beamFootprint(): a convex polygon of up to
// six corners, or its box where it has none) as a fan of four triangles, 12 vertices a beam
// pulled from the records (no vertex buffer); the fragment stage (inscatter_raster.frag)
// integrates that beam along the pixel's ray, and additive blending sums the beams in their
// order, as the compute pass (inscatter_beams.comp) sums them per pixel.
#include "inscatter_beam.glsl"
layout(location = 0) flat out uint beam;

// Corner c of beam b's footprint polygon.
vec2 hullCorner(uint b, int c) { return (c & 1) == 0 ? beams[b].hull[c / 2].xy : beams[b].hull[c / 2].zw; }

void main() {
  beam = uint(gl_VertexIndex) / 12u;
  const int tri = int(uint(gl_VertexIndex) % 12u) / 3, vertex = int(uint(gl_VertexIndex) % 3u);
  const vec4 r = beams[beam].rect;
  const int n = int(beams[beam].flux.w);
  gl_Position = vec4(-4.0, -4.0, 0.0, 1.0);  // outside the clip volume: nothing drawn
  if (!(r.x <= r.y && r.z <= r.w)) return;    // a beam that reaches no pixel
  vec2 at;
  if (n < 3) {
    // The box alone: pixel (i, j) spans [i, i + 1) x [j, j + 1) in framebuffer coordinates (y
    // down), its centre sampled, so columns x..y and rows z..w are [x, y + 1] x [z, w + 1].
    if (tri >= 2) return;
    const vec2 quad[6] = vec2[6](vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 0), vec2(1, 1), vec2(0, 1));
    at = mix(r.xz, r.yw + 1.0, quad[3 * tri + vertex]);
  } else {
    // The fan (0, t + 1, t + 2) of the polygon with every edge moved out by 1/32 pixel (each
    // corner to where its two moved edges meet, at most 8 pixels out): every centre within the
    // fragment test's 1/64-pixel margin of the footprint is drawn. (Fragments beyond the box or
    // the footprint integrate nothing.)
    if (tri + 2 >= n) return;
    vec2 mean = vec2(0.0);
    for (int c = 0; c < 6; ++c)
      if (c < n) mean += hullCorner(beam, c);
    mean /= float(n);
    const int corner = vertex == 0 ? 0 : tri + vertex;
    const vec2 p = hullCorner(beam, corner), prev = hullCorner(beam, (corner + n - 1) % n), next = hullCorner(beam, (corner + 1) % n);
    // Each edge's unit normal away from the mean (none for an edge of no length).
    vec2 normals[2];
    const vec2 edges[2] = vec2[2](p - prev, next - p), mids[2] = vec2[2](0.5 * (p + prev), 0.5 * (p + next));
    for (int k = 0; k < 2; ++k) {
      const float len = length(edges[k]);
      vec2 nk = len > 0.0 ? vec2(edges[k].y, -edges[k].x) / len : vec2(0.0);
      normals[k] = dot(nk, mids[k] - mean) < 0.0 ? -nk : nk;
    }
    if (normals[0] == vec2(0.0)) normals[0] = normals[1];
    if (normals[1] == vec2(0.0)) normals[1] = normals[0];
    const vec2 miter = (normals[0] + normals[1]) / max(1.0 + dot(normals[0], normals[1]), 1e-6);
    const float kMargin = 1.0 / 32.0;
    at = p + kMargin * miter * min(1.0, 8.0 / max(kMargin * length(miter), 1e-30));
  }
  const float res = U.forward.w;
  gl_Position = vec4(2.0 * at / res - 1.0, 0.0, 1.0);
}
