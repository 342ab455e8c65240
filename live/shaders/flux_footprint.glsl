// A beam's exact flux splat: its footprint (p0, p1, p2 in continuous pixel coordinates) clipped
// to every pixel of its bounding box (Sutherland-Hodgman, then the shoelace area), the flux
// shared by area. The CPU's splatBeamFlux() (runtime/src/wavefront_splat.cpp) gives each pixel
// the same exact share by another algorithm (column cuts, and coverage accumulation for large
// footprints); the live tests compare the two frames. Needs the `image` buffer of floats (atomic
// adds) declared before, and RES, PIXEL_AREA set.
int RES;
float PIXEL_AREA;

void addPixel(int x, int y, vec3 v) {
  if (x < 0 || y < 0 || x >= RES || y >= RES) return;
  int p = 3 * (y * RES + x);
  atomicAdd(image[p], v.x);
  atomicAdd(image[p + 1], v.y);
  atomicAdd(image[p + 2], v.z);
}

// Area of triangle t inside the unit pixel square at (x0, y0) (Sutherland-Hodgman + shoelace).
float clippedArea(vec2 t0, vec2 t1, vec2 t2, float x0, float y0) {
  vec2 poly[9], next[9];
  vec2 origin = vec2(x0, y0);  // in the pixel's own coordinates: small numbers, no cancellation
  poly[0] = t0 - origin; poly[1] = t1 - origin; poly[2] = t2 - origin;
  x0 = 0.0; y0 = 0.0;
  int n = 3;
  for (int side = 0; side < 4 && n > 0; ++side) {
    int axis = side / 2;
    bool keep_greater = side % 2 == 0;
    float b = side == 0 ? x0 : side == 1 ? x0 + 1.0 : side == 2 ? y0 : y0 + 1.0;
    int m = 0;
    for (int k = 0; k < n; ++k) {
      vec2 p = poly[k], q = poly[(k + 1) % n];
      bool pin = keep_greater ? p[axis] >= b : p[axis] <= b;
      bool qin = keep_greater ? q[axis] >= b : q[axis] <= b;
      if (pin) next[m++] = p;
      if (pin != qin) next[m++] = p + (b - p[axis]) / (q[axis] - p[axis]) * (q - p);
    }
    for (int k = 0; k < m; ++k) poly[k] = next[k];
    n = m;
  }
  float area = 0.0;
  for (int k = 0; k < n; ++k) { vec2 p = poly[k], q = poly[(k + 1) % n]; area += p.x * q.y - q.x * p.y; }
  return 0.5 * abs(area);
}

void splatFootprint(vec2 p0, vec2 p1, vec2 p2, vec3 flux) {
  float area2 = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
  int x0 = max(0, int(floor(min(p0.x, min(p1.x, p2.x))))), x1 = min(RES - 1, int(floor(max(p0.x, max(p1.x, p2.x)))));
  int y0 = max(0, int(floor(min(p0.y, min(p1.y, p2.y))))), y1 = min(RES - 1, int(floor(max(p0.y, max(p1.y, p2.y)))));
  float footprint = 0.5 * abs(area2);
  if (!(footprint > 1e-6)) {
    vec2 g = (p0 + p1 + p2) / 3.0;
    addPixel(int(floor(g.x)), int(floor(g.y)), flux / PIXEL_AREA);
    return;
  }
  vec2 bmin = floor(min(p0, min(p1, p2))), bmax = floor(max(p0, max(p1, p2)));
  if (bmin == bmax) { addPixel(int(bmin.x), int(bmin.y), flux / PIXEL_AREA); return; }  // inside one pixel
  // Whole pixels inside take a full share, pixels outside an edge none; edge pixels are clipped.
  float orient = area2 > 0.0 ? 1.0 : -1.0;
  vec2 tp[3] = vec2[3](p0, p1, p2);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      bool all_in = true, all_out = false;
      for (int k = 0; k < 3 && !all_out; ++k) {
        vec2 a = tp[(k + 1) % 3], b = tp[(k + 2) % 3];
        vec4 cx = vec4(x, x + 1, x, x + 1), cy = vec4(y, y, y + 1, y + 1);
        vec4 e = orient * ((b.x - a.x) * (cy - a.y) - (b.y - a.y) * (cx - a.x));
        all_in = all_in && all(greaterThanEqual(e, vec4(0.0)));
        all_out = all(lessThan(e, vec4(0.0)));
      }
      if (all_out) continue;
      float overlap = all_in ? 1.0 : clippedArea(p0, p1, p2, float(x), float(y));
      if (overlap > 0.0) addPixel(x, y, flux * (overlap / footprint) / PIXEL_AREA);
    }
}
