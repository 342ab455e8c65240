#version 450
// Each pixel of a footprint's grown region (beam_cover.vert) adds the beam's E/E0 times the exact
// overlap of the footprint with the pixel: wholly covered pixels at once, edge pixels by the
// area formula below, the rest discarded. No arrays: clipping as flux_footprint.glsl's compute
// splat does (Sutherland-Hodgman over private arrays indexed at run time) made the whole draw 6 x
// slower on lavapipe (2.9 s against 0.47 s on the demo's bunny).
layout(location = 0) flat in vec4 corners01;
layout(location = 1) flat in vec4 corner2;
layout(location = 2) flat in vec3 value;
layout(location = 0) out vec4 colour;

// The integral over x in the unit pixel [0, 1] of clamp(y(x), 0, 1) along the segment a -> b
// (pixel coordinates, y(x) linear), without sign: the segment clipped to the pixel's columns, then
// split by where y crosses 0 and 1 into parts below (0), inside (its mean) and above (1).
float areaBelow(vec2 a, vec2 b) {
  const float xa = min(a.x, b.x), xb = max(a.x, b.x);
  const float xs = max(xa, 0.0), xe = min(xb, 1.0);
  if (!(xe > xs)) return 0.0;
  // y at the clipped ends (the fraction along the segment in [0, 1]: no large slopes).
  const float dx = b.x - a.x;
  const float ys = a.y + (xs - a.x) / dx * (b.y - a.y), ye = a.y + (xe - a.x) / dx * (b.y - a.y);
  const float lo = min(ys, ye), hi = max(ys, ye), d = hi - lo;
  if (!(d > 0.0)) return (xe - xs) * clamp(lo, 0.0, 1.0);
  const float below = clamp(-lo / d, 0.0, 1.0), above = clamp((hi - 1.0) / d, 0.0, 1.0);
  const float inside = max(1.0 - below - above, 0.0);
  return (xe - xs) * (above + inside * 0.5 * (max(lo, 0.0) + min(hi, 1.0)));
}

// Area of the counter-clockwise triangle t (in the pixel's own coordinates) inside the unit
// square: by Green's theorem the area between its upper and lower chains, each column's height
// clamped to the square: edges running left to right (the lower chain) subtract, the others add.
float pixelOverlap(vec2 t0, vec2 t1, vec2 t2) {
  float area = 0.0;
  area += (t1.x > t0.x ? -1.0 : 1.0) * areaBelow(t0, t1);
  area += (t2.x > t1.x ? -1.0 : 1.0) * areaBelow(t1, t2);
  area += (t0.x > t2.x ? -1.0 : 1.0) * areaBelow(t2, t0);
  return max(area, 0.0);
}

void main() {
  if (corner2.z != 0.0) {  // the whole flux in this pixel
    colour = vec4(value, 0.0);
    return;
  }
  const vec2 pixel = floor(gl_FragCoord.xy), centre = pixel + 0.5;
  const vec2 t0 = corners01.xy, t1 = corners01.zw, t2 = corner2.xy;
  // Each edge's side function at the pixel's centre against its range over the pixel: the pixel
  // is outside when one edge has all of it outside, wholly inside when every edge has all inside.
  const vec2 d0 = t1 - t0, d1 = t2 - t1, d2 = t0 - t2;
  const vec3 e = vec3(d0.x * (centre.y - t0.y) - d0.y * (centre.x - t0.x), d1.x * (centre.y - t1.y) - d1.y * (centre.x - t1.x),
                      d2.x * (centre.y - t2.y) - d2.y * (centre.x - t2.x));
  const vec3 spread = 0.5 * vec3(abs(d0.x) + abs(d0.y), abs(d1.x) + abs(d1.y), abs(d2.x) + abs(d2.y));
  if (any(lessThanEqual(e, -spread))) discard;
  const float overlap = all(greaterThanEqual(e, spread)) ? 1.0 : pixelOverlap(t0 - pixel, t1 - pixel, t2 - pixel);
  if (!(overlap > 0.0)) discard;
  colour = vec4(value * overlap, 0.0);
}
