#version 450
// The rasterised light map of a wavefront frame with exact coverage: each beam's footprint on the
// receiver drawn as the region of pixels it overlaps, and each of those pixels taking the exact
// overlap of the footprint with it (beam_cover.frag), so that the map is the exact splat's
// (flux_footprint.glsl) to float rounding at the cost of the pixels each footprint touches.
// The region is the footprint grown by half a pixel on every side, the Minkowski sum of the
// triangle and a pixel square: a pixel overlaps the triangle exactly when its centre lies in that
// convex heptagon, whose corners are the triangle's corners each moved to the square's corners
// that are extreme between the normals of its two edges (a full turn of the normals passes the
// square's four corners once). 7 vertices a beam, the heptagon's corners, drawn as a fan of 5
// triangles by the index buffer (raster_pass.h); a footprint collapsed onto a caustic point or
// inside one pixel is a small triangle at that pixel's centre carrying all of its flux (corners 3
// to 6 on corner 2: the fan's other triangles have no area), as the exact splat's step 1 puts it. Vertices are pulled from
// beam_splat.comp's records; the receiver is the live parameters' (receiver.glsl).
#include "common.glsl"
struct Beam {
  vec4 x[3];  // exit points (w unused)
  vec4 w[3];  // unit directions
  vec4 flux;  // xyz: Phi (world units)
};
layout(std430, binding = 2) readonly buffer Beams { Beam beams[]; };
layout(location = 0) flat out vec4 corners01;  // the footprint's corners 0 and 1, counter-clockwise (pixels)
layout(location = 1) flat out vec4 corner2;    // xy: corner 2; z: 1 where the pixel drawn takes the whole flux
layout(location = 2) flat out vec3 value;      // E/E0 of a wholly covered pixel (or of the whole flux in one)
#include "receiver.glsl"

// Half a pixel, and a margin over the rasteriser's snapping of the corners to its sub-pixel grid
// (at least 4 bits on any Vulkan device, so each corner moves by up to 1/32 px; lavapipe has 8): a
// pixel the margin adds has no overlap and is discarded.
const float kHalf = 0.5 + 1.0 / 16.0;

// The quarter turn an edge's outward normal lies in, half-open: [0, 90), [90, 180), ... degrees.
int quadrant(vec2 n) {
  if (n.x > 0.0 && n.y >= 0.0) return 0;
  if (n.x <= 0.0 && n.y > 0.0) return 1;
  if (n.x < 0.0 && n.y <= 0.0) return 2;
  return 3;
}
// The square's corner extreme along every normal of quadrant q.
vec2 squareCorner(int q) {
  return vec2(q == 0 || q == 3 ? kHalf : -kHalf, q <= 1 ? kHalf : -kHalf);
}

void main() {
  const uint beam = uint(gl_VertexIndex) / 7u, k = uint(gl_VertexIndex) % 7u;
  const Beam b = beams[beam];
  const float res = P.plane_normal.w, pixel = 2.0 * P.plane_centre.w / res;
  gl_Position = vec4(-4.0, -4.0, 0.0, 1.0);  // outside the clip volume: nothing drawn
  corners01 = vec4(0.0), corner2 = vec4(0.0), value = vec3(0.0);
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
  const float area2 = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
  const float footprint = 0.5 * abs(area2);  // pixels
  const vec2 fmin = floor(min(p[0], min(p[1], p[2]))), fmax = floor(max(p[0], max(p[1], p[2])));
  vec2 at;
  if (!(footprint > 1e-6) || fmin == fmax) {
    // 1. Collapsed onto a caustic point (all of it in the centroid's pixel) or inside one pixel.
    const vec2 in_pixel = !(footprint > 1e-6) ? floor((p[0] + p[1] + p[2]) / 3.0) : fmin;
    const vec2 around[3] = vec2[3](vec2(-0.25, -0.25), vec2(0.25, -0.25), vec2(0.0, 0.25));
    at = in_pixel + 0.5 + around[min(k, 2u)];
    corner2.z = 1.0;
    value = b.flux.xyz / (pixel * pixel);
  } else {
    // 2. Counter-clockwise, then the heptagon: at corner i the normals turn from the incoming
    // edge's to the outgoing edge's, and the square's corners of each quarter passed are added.
    if (area2 < 0.0) { const vec2 t = p[1]; p[1] = p[2]; p[2] = t; }
    vec2 hull[7];
    int n = 0;
    bool whole_turn = true;
    for (int i = 0; i < 3; ++i) {
      const vec2 d_in = p[i] - p[(i + 2) % 3], d_out = p[(i + 1) % 3] - p[i];
      const int q_in = quadrant(vec2(d_in.y, -d_in.x)), q_out = quadrant(vec2(d_out.y, -d_out.x));
      for (int q = q_in;; q = (q + 1) % 4) {
        if (n == 7) { whole_turn = false; break; }
        hull[n] = p[i] + squareCorner(q);
        n += 1;
        if (q == q_out) break;
      }
    }
    if (!whole_turn || n != 7) {
      // A sliver whose rounded edges do not turn once (never seen): its grown bounding box.
      const vec2 lo = min(p[0], min(p[1], p[2])) - kHalf, hi = max(p[0], max(p[1], p[2])) + kHalf;
      hull[0] = lo, hull[1] = vec2(hi.x, lo.y), hull[2] = hi, hull[3] = vec2(lo.x, hi.y);
      n = 4;
    }
    // Corners past the polygon's (the box's 4) on its last: the fan's triangles there have no area.
    at = hull[min(int(k), n - 1)];
    corners01 = vec4(p[0], p[1]);
    corner2.xy = p[2];
    value = b.flux.xyz / (footprint * pixel * pixel);
  }
  // Framebuffer pixel (i, j) is the map's texel (i, j): NDC = 2 x / res - 1 on both axes (y down).
  gl_Position = vec4(2.0 * at / res - 1.0, 0.0, 1.0);
}
