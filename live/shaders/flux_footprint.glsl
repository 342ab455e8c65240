// A beam's exact flux splat: each pixel takes the share of the flux that is the overlap of the
// beam's footprint (p0, p1, p2 in continuous pixel coordinates) with it, as a fraction of the
// footprint. The algorithm of the CPU's splatBeamFlux() (runtime/src/wavefront_splat.cpp), step
// for step, so that the two differ only by float rounding and the order of atomic adds:
//   1. a footprint collapsed onto a caustic point, or inside one pixel: all of it in that pixel;
//   2. within 3 x 3 pixels and wholly in the image: cut into columns, each column into its
//      pixels, every piece's area once, the flux shared by the pieces' areas (all of it lands);
//   3. larger: row by row, the pixels between the strip's inner bounds wholly covered, only the
//      pixels its edges cross clipped (Sutherland-Hodgman, then the shoelace area).
// (The CPU also has a coverage buffer for step 3, the same exact shares by signed-area
// accumulation; atomics make that no cheaper here.) Tests: FluxSplat.SharesAreTheExactOverlaps
// (CPU) and GpuLookup.FluxSplatSharesAreTheExactOverlaps (this file), both against clipping in
// double. Needs the `image` buffer of floats (atomic adds) declared before, and RES, PIXEL_AREA set.
int RES;
float PIXEL_AREA;

void addPixel(int x, int y, vec3 v) {
  if (x < 0 || y < 0 || x >= RES || y >= RES) return;
  int p = 3 * (y * RES + x);
  atomicAdd(image[p], v.x);
  atomicAdd(image[p + 1], v.y);
  atomicAdd(image[p + 2], v.z);
}

// Area of triangle t inside the unit pixel square at (x0, y0), in the pixel's own coordinates
// (small numbers, no cancellation): clippedArea() of the CPU.
float clippedArea(vec2 t0, vec2 t1, vec2 t2, float x0, float y0) {
  vec2 poly[9], next[9];
  vec2 origin = vec2(x0, y0);
  poly[0] = t0 - origin; poly[1] = t1 - origin; poly[2] = t2 - origin;
  int n = 3;
  for (int side = 0; side < 4 && n > 0; ++side) {
    int axis = side / 2;
    bool keep_greater = side % 2 == 0;
    float b = keep_greater ? 0.0 : 1.0;
    int m = 0;
    for (int k = 0; k < n; ++k) {
      vec2 p = poly[k], q = poly[(k + 1) % n];
      bool pin = keep_greater ? p[axis] >= b : p[axis] <= b;
      bool qin = keep_greater ? q[axis] >= b : q[axis] <= b;
      if (pin) { next[m] = p; m += 1; }
      if (pin != qin) { next[m] = p + (b - p[axis]) / (q[axis] - p[axis]) * (q - p); m += 1; }
    }
    for (int k = 0; k < m; ++k) poly[k] = next[k];
    n = m;
  }
  float area = 0.0;
  for (int k = 0; k < n; ++k) { vec2 p = poly[k], q = poly[(k + 1) % n]; area += p.x * q.y - q.x * p.y; }
  return 0.5 * abs(area);
}

// A convex polygon of at most 10 corners: a triangle cut by up to four lines (the CPU's Piece).
struct Piece {
  vec2 v[10];
  int n;
};

// Cuts convex `in_piece` by the line {p[axis] = c} into the parts below (lo) and above (hi).
void cutPiece(Piece in_piece, int axis, float c, out Piece lo, out Piece hi) {
  lo.n = 0;
  hi.n = 0;
  for (int k = 0; k < in_piece.n; ++k) {
    vec2 p = in_piece.v[k], q = in_piece.v[(k + 1) % in_piece.n];
    float dp = p[axis] - c, dq = q[axis] - c;
    if (dp <= 0.0) { lo.v[lo.n] = p; lo.n += 1; }
    if (dp >= 0.0) { hi.v[hi.n] = p; hi.n += 1; }
    if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) {
      vec2 x = p + (dp / (dp - dq)) * (q - p);
      x[axis] = c;  // exactly on the line
      lo.v[lo.n] = x; lo.n += 1;
      hi.v[hi.n] = x; hi.n += 1;
    }
  }
}

float shoelace(Piece p) {
  float area = 0.0;
  for (int k = 0; k < p.n; ++k) { vec2 a = p.v[k], b = p.v[(k + 1) % p.n]; area += a.x * b.y - b.x * a.y; }
  return 0.5 * abs(area);
}

// The footprint on the line y = yl: [xl, xr] (empty when xl > xr).
void footprintSpan(vec2 tp[3], float yl, out float xl, out float xr) {
  xl = 1.0 / 0.0;
  xr = -1.0 / 0.0;
  for (int k = 0; k < 3; ++k) {
    vec2 a = tp[k], b = tp[(k + 1) % 3];
    if (a.y == b.y) {
      if (a.y == yl) { xl = min(xl, min(a.x, b.x)); xr = max(xr, max(a.x, b.x)); }
    } else if ((a.y - yl) * (b.y - yl) <= 0.0) {
      float x = a.x + (yl - a.y) / (b.y - a.y) * (b.x - a.x);
      xl = min(xl, x);
      xr = max(xr, x);
    }
  }
}

void splatFootprint(vec2 p0, vec2 p1, vec2 p2, vec3 flux) {
  vec2 tp[3] = vec2[3](p0, p1, p2);
  float area2 = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
  float footprint = 0.5 * abs(area2);  // pixels
  // 1. Collapsed onto a caustic point: all of it in one pixel.
  if (!(footprint > 1e-6)) {
    vec2 g = (p0 + p1 + p2) / 3.0;
    addPixel(int(floor(g.x)), int(floor(g.y)), flux / PIXEL_AREA);
    return;
  }
  vec2 fmin = floor(min(p0, min(p1, p2))), fmax = floor(max(p0, max(p1, p2)));
  if (fmax.x < 0.0 || fmax.y < 0.0 || fmin.x >= float(RES) || fmin.y >= float(RES)) return;
  int x0 = max(0, int(fmin.x)), x1 = min(RES - 1, int(fmax.x));
  int y0 = max(0, int(fmin.y)), y1 = min(RES - 1, int(fmax.y));
  if (fmin == fmax) { addPixel(x0, y0, flux / PIXEL_AREA); return; }  // inside one pixel
  // 2. Within 3 x 3 pixels, wholly in the image: columns, then pixels, each piece's area once.
  if (x1 - x0 <= 2 && y1 - y0 <= 2 && fmin.x >= 0.0 && fmin.y >= 0.0 && fmax.x < float(RES) && fmax.y < float(RES)) {
    Piece rest;
    rest.n = 3;
    for (int k = 0; k < 3; ++k) rest.v[k] = tp[k] - fmin;
    float share[9] = float[9](0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    float total = 0.0;
    for (int x = x0; x <= x1 && rest.n > 0; ++x) {
      Piece column, next_rest;
      if (x < x1) {
        cutPiece(rest, 0, float(x - x0 + 1), column, next_rest);
        rest = next_rest;
      } else {
        column = rest;  // the last column is all that was left
        rest.n = 0;
      }
      Piece cell = column;
      for (int y = y0; y <= y1 && cell.n > 0; ++y) {
        Piece pixel_piece, above;
        if (y < y1) {
          cutPiece(cell, 1, float(y - y0 + 1), pixel_piece, above);
          cell = above;
        } else {
          pixel_piece = cell;
          cell.n = 0;
        }
        float a = pixel_piece.n >= 3 ? shoelace(pixel_piece) : 0.0;
        share[3 * (y - y0) + (x - x0)] = a;
        total += a;
      }
    }
    if (!(total > 0.0)) {  // rounding left no area: all of it at the centroid
      vec2 g = (p0 + p1 + p2) / 3.0;
      addPixel(int(g.x), int(g.y), flux / PIXEL_AREA);
      return;
    }
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        float a = share[3 * (y - y0) + (x - x0)];
        if (a > 0.0) addPixel(x, y, flux * (a / total) / PIXEL_AREA);
      }
    return;
  }
  // 3. Row by row: in the strip [y, y + 1] the footprint spans [xa, xb]; the pixels between the
  // largest left and the smallest right bound of its top and bottom lines are wholly inside (a
  // convex shape's left bound is convex, its right bound concave: their extremes over the strip
  // are at its ends); only the pixels its edges cross are clipped.
  float ty0 = min(p0.y, min(p1.y, p2.y)), ty1 = max(p0.y, max(p1.y, p2.y));
  for (int y = y0; y <= y1; ++y) {
    float s0 = max(float(y), ty0), s1 = min(float(y + 1), ty1);
    float l0, r0, l1, r1;
    footprintSpan(tp, s0, l0, r0);
    footprintSpan(tp, s1, l1, r1);
    float xa = min(l0, l1), xb = max(r0, r1);
    for (int k = 0; k < 3; ++k)
      if (tp[k].y > s0 && tp[k].y < s1) { xa = min(xa, tp[k].x); xb = max(xb, tp[k].x); }
    if (!(xa <= xb)) continue;
    int f0 = 1, f1 = 0;  // wholly covered columns [f0, f1): only where it spans the whole strip
    if (ty0 <= float(y) && ty1 >= float(y + 1)) { f0 = int(ceil(max(l0, l1))); f1 = int(floor(min(r0, r1))); }
    int c0 = max(x0, int(floor(xa))), c1 = min(x1, int(floor(xb)));
    for (int x = c0; x <= c1; ++x) {
      float overlap = x >= f0 && x + 1 <= f1 ? 1.0 : clippedArea(p0, p1, p2, float(x), float(y));
      if (overlap > 0.0) addPixel(x, y, flux * (overlap / footprint) / PIXEL_AREA);
    }
  }
}
