// The beams in a medium, one beam's share of one pixel: runtime/src/beam_inscatter.cpp in float
// (beam_inscatter.h states the method: the view ray's intervals inside the warped prism between
// the roots of three edge quadratics and of the characteristic polynomial a; eq. 4 with 1/|a|
// integrated exactly, or eq. 5). Included by the two passes that sum it over the beams:
// inscatter_beams.comp (one invocation a pixel, looping over the beams) and inscatter_raster.vert
// / .frag (each beam's screen box drawn, one fragment a covered pixel, additive blending).
struct Beam {
  vec4 x[3];  // exit points
  vec4 w[3];  // unit directions
  vec4 flux;  // Phi / E0; w: corners of the footprint (0: its box alone)
  vec4 rect;  // pixel columns x..y, rows z..w it can reach (inclusive)
  vec4 hull[3];  // the footprint's corners (xy, zw), counter-clockwise, in pixel coordinates
};
layout(std430, binding = 2) readonly buffer Beams { Beam beams[]; };
layout(std140, binding = 3) uniform Inscatter {
  vec4 eye;         // w: tan(fov / 2)
  vec4 forward;     // w: res
  vec4 right;       // w: the end of this chunk of beams (exact as a float below 2^24)
  vec4 up;          // w: 1 integrated (eq. 4), 0 one sample (eq. 5)
  vec4 scattering;  // w: g
  vec4 absorption;  // w: region type (0 everywhere, 1 box, 2 below)
  vec4 region_a;    // box min, or the surface's point
  vec4 region_b;    // box max, or its unit normal (up)
  vec4 reach;       // xyz: centre, w: radius
  vec4 misc;        // x: pieces, y: the first beam of this chunk
} U;

const float kPi = 3.14159265358979;

bool regionClip(vec3 o, vec3 d, inout float t0, inout float t1) {
  const int type = int(U.absorption.w);
  if (type == 1) {
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0) {
        if (o[a] < U.region_a[a] || o[a] > U.region_b[a]) return false;
        continue;
      }
      float ta = (U.region_a[a] - o[a]) / d[a], tb = (U.region_b[a] - o[a]) / d[a];
      if (ta > tb) { const float s = ta; ta = tb; tb = s; }
      t0 = max(t0, ta);
      t1 = min(t1, tb);
    }
  } else if (type == 2) {
    const float h0 = dot(o - U.region_a.xyz, U.region_b.xyz), dn = dot(d, U.region_b.xyz);
    if (dn == 0.0) {
      if (h0 > 0.0) return false;
    } else if (dn > 0.0) {
      t1 = min(t1, -h0 / dn);
    } else {
      t0 = max(t0, -h0 / dn);
    }
  }
  return t0 < t1;
}

float lengthInside(vec3 a, vec3 b) {
  const float len = length(b - a);
  if (!(len > 0.0)) return 0.0;
  float t0 = 0.0, t1 = len;
  return regionClip(a, (b - a) / len, t0, t1) ? t1 - t0 : 0.0;
}

vec3 attenuation(float len) { return exp(-(U.scattering.xyz + U.absorption.xyz) * len); }

float henyeyGreenstein(float c, float g) {
  const float denom = 1.0 + g * g - 2.0 * g * c;
  return (1.0 - g * g) / (4.0 * kPi * denom * sqrt(max(denom, 1e-12)));
}

bool sphereInterval(vec3 o, vec3 v, vec3 c, float r, out float t0, out float t1) {
  const vec3 oc = o - c;
  const float b = dot(oc, v);
  const vec3 perp = oc - b * v;
  const float disc = r * r - dot(perp, perp);
  t0 = 0.0, t1 = -1.0;
  if (!(disc >= 0.0)) return false;
  const float h = sqrt(disc);
  t0 = -b - h, t1 = -b + h;
  return true;
}

// Quadratics c.x + c.y t + c.z t^2; 2D linear points p + t q as vec4(p, q).
float qat(vec3 c, float t) { return (c.z * t + c.y) * t + c.x; }
float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }
vec3 crossLinear(vec4 a, vec4 b) {
  return vec3(cross2(a.xy, b.xy), cross2(a.xy, b.zw) + cross2(a.zw, b.xy), cross2(a.zw, b.zw));
}
bool nearlyLinear(vec3 q, float span, float t) {
  const float w = span + abs(t);
  return abs(q.z) * w * w <= 1e-6 * (abs(q.y) * w + abs(q.x));
}

// The real roots of q in (lo, hi): how many (0-2), in r0 then r1.
int rootsInside(vec3 q, float lo, float hi, out float r0, out float r1) {
  int n = 0;
  r0 = 0.0, r1 = 0.0;
  if (nearlyLinear(q, hi - lo, lo)) {
    if (q.y != 0.0) {
      const float r = -q.x / q.y;
      if (r > lo && r < hi) r0 = r, n = 1;
    }
    return n;
  }
  const float disc = q.y * q.y - 4.0 * q.z * q.x;
  if (disc < 0.0) return 0;
  const float h = -0.5 * (q.y + (q.y >= 0.0 ? sqrt(disc) : -sqrt(disc)));
  const float ra = h / q.z;
  if (ra > lo && ra < hi) r0 = ra, n = 1;
  if (h != 0.0) {
    const float rb = q.x / h;
    if (rb > lo && rb < hi) {
      if (n == 0) r0 = rb;
      else r1 = rb;
      ++n;
    }
  }
  return n;
}

// log(1 + x), accurate for small x (float has no log1p).
float log1p_(float x) { return abs(x) < 1e-3 ? x * (1.0 - x * (0.5 - x / 3.0)) : log(1.0 + x); }
// log|(s1 - r) / (s0 - r)| as log1p of the relative step: no difference of two large logs.
float logRatio(float s0, float s1, float r, float floor_t) {
  const float den = (s0 - r) >= 0.0 ? max(s0 - r, floor_t) : min(s0 - r, -floor_t);
  return log1p_(max((s1 - s0) / den, -1.0 + 1e-7));
}

float inverseIntegral(vec3 q, float s0, float s1) {
  const float floor_t = 1e-6 * (1.0 + abs(s0) + abs(s1));
  if (nearlyLinear(q, s1 - s0, s0)) {
    if (abs(q.y) * (s1 - s0) <= 1e-6 * abs(q.x)) return (s1 - s0) / abs(q.x);
    const float r = -q.x / q.y;
    return abs(logRatio(s0, s1, r, floor_t) / q.y);
  }
  const float disc = q.y * q.y - 4.0 * q.z * q.x;
  if (disc < 0.0) {
    // atan difference as one atan: atan(a) - atan(b) = atan((a - b) / (1 + a b)) (same branch).
    const float k = sqrt(-disc);
    const float a = (2.0 * q.z * s1 + q.y) / k, b = (2.0 * q.z * s0 + q.y) / k;
    const float d = 1.0 + a * b > 0.0 ? atan((a - b) / (1.0 + a * b)) : atan(a) - atan(b);
    return abs(2.0 / k * d);
  }
  const float h = -0.5 * (q.y + (q.y >= 0.0 ? sqrt(disc) : -sqrt(disc)));
  const float r1 = h / q.z, r2 = h != 0.0 ? q.x / h : r1;
  if (abs(r1 - r2) <= 1e-6 * (1.0 + abs(r1))) {
    const float a = max(abs(s1 - r1), floor_t) * sign(s1 - r1), b = max(abs(s0 - r1), floor_t) * sign(s0 - r1);
    return abs((a - b) / (q.z * a * b));  // -1/(c2 a) + 1/(c2 b), as one fraction
  }
  return abs((logRatio(s0, s1, r1, floor_t) - logRatio(s0, s1, r2, floor_t)) / (q.z * (r1 - r2)));
}

vec3 beamInscatterBody(Beam beam, vec3 o, vec3 v, float t0, float t1, float medium_start);

// Whether the view ray's interval [s0, s1] between breakpoints lies inside the beam (long enough,
// not on a caustic of a, on the inner side of all three edges at its middle); a: a there.
bool insideInterval(float s0, float s1, const vec3 edge[3], vec3 area2, float a_exit, out float a) {
  a = 0.0;
  if (!(s1 - s0 > 1e-6 * (1.0 + abs(s0)))) return false;
  const float mid = 0.5 * (s0 + s1);
  a = qat(area2, mid);
  if (!(abs(a) > 1e-6 * a_exit)) return false;
  bool inside = true;
  for (int k = 0; k < 3; ++k) inside = inside && qat(edge[k], mid) * a >= 0.0;
  return inside;
}

// The in-scattered radiance from the inside interval [s0, s1] (a at its middle): eq. 4 in
// `pieces` parts, each with its own attenuation, or eq. 5.
vec3 intervalInscatter(float s0, float s1, float a, vec3 o, vec3 v, vec3 area2, vec3 mean_x, vec3 mean_w, float medium_start,
                       vec3 flux2, vec3 scatter) {
  vec3 sum = vec3(0.0);
  const int parts = U.up.w > 0.5 ? max(1, int(U.misc.x)) : 1;
  for (int p = 0; p < parts; ++p) {
    const float u0 = s0 + (s1 - s0) * float(p) / float(parts), u1 = s0 + (s1 - s0) * float(p + 1) / float(parts);
    const float um = 0.5 * (u0 + u1);
    const vec3 pt = o + um * v;
    const float back = max(0.0, dot(pt - mean_x, mean_w));
    const vec3 T = attenuation(um - medium_start + lengthInside(pt - back * mean_w, pt));
    const float w = U.up.w > 0.5 ? inverseIntegral(area2, u0, u1) : (u1 - u0) / abs(a);
    sum += w * flux2 * scatter * T;
  }
  return sum;
}

// The pair in ascending order.
void exchange(inout float a, inout float b) {
  const float lo = min(a, b);
  b = max(a, b), a = lo;
}

// A beam's share, where float roundoff left a negative or infinite value: none.
vec3 beamInscatter(Beam beam, vec3 o, vec3 v, float t0, float t1, float medium_start) {
  vec3 r = beamInscatterBody(beam, o, v, t0, t1, medium_start);
  return all(greaterThanEqual(r, vec3(0.0))) && !any(isinf(r)) ? r : vec3(0.0);
}

vec3 beamInscatterBody(Beam beam, vec3 o, vec3 v, float t0, float t1, float medium_start) {
  const vec3 S = beam.x[0].xyz, d = normalize(beam.w[0].xyz);
  // orthonormalBasis (basis.h)
  const float sgn = d.z >= 0.0 ? 1.0 : -1.0;
  const float ba = -1.0 / (sgn + d.z), bb = d.x * d.y * ba;
  const vec3 e1 = vec3(1.0 + sgn * d.x * d.x * ba, sgn * bb, -sgn * d.x), e2 = vec3(bb, sgn + d.y * d.y * ba, -d.y);
  vec3 mean_w = vec3(0.0), mean_x = vec3(0.0);
  float lambda_min = 0.0, cos_k[3];
  bool parallel = true;  // no return inside a loop (lavapipe)
  for (int k = 0; k < 3; ++k) {
    cos_k[k] = dot(beam.w[k].xyz, d);
    parallel = parallel && cos_k[k] > 0.1;
    lambda_min = max(lambda_min, dot(beam.x[k].xyz - S, d));
    mean_w += beam.w[k].xyz;
    mean_x += beam.x[k].xyz / 3.0;
  }
  if (!parallel) return vec3(0.0);
  mean_w = normalize(mean_w);
  const float cos_mean = dot(mean_w, d);
  const float l0 = dot(o - S, d), l1 = dot(v, d);
  const vec4 x = vec4(dot(o - S, e1), dot(o - S, e2), dot(v, e1), dot(v, e2));
  vec4 corner[3];
  for (int k = 0; k < 3; ++k) {
    const vec3 xk = beam.x[k].xyz - S, wk = beam.w[k].xyz;
    const float m0 = (l0 - dot(xk, d)) / cos_k[k], m1 = l1 / cos_k[k];
    const vec3 p = xk + m0 * wk, q = m1 * wk;
    corner[k] = vec4(dot(p, e1), dot(p, e2), dot(q, e1), dot(q, e2));
  }
  vec3 edge[3];
  for (int k = 0; k < 3; ++k) edge[k] = crossLinear(corner[(k + 1) % 3] - corner[k], x - corner[k]);
  const vec3 area2 = crossLinear(corner[1] - corner[0], corner[2] - corner[0]);
  float lo = t0, hi = t1;
  if (l1 > 0.0) lo = max(lo, (lambda_min - l0) / l1);
  else if (l1 < 0.0) hi = min(hi, (lambda_min - l0) / l1);
  else if (l0 < lambda_min) return vec3(0.0);
  if (!(lo < hi)) return vec3(0.0);
  // The breakpoints: the roots inside (lo, hi) of the three edge quadratics and of a, two slots
  // a quadratic (hi where it has fewer), sorted by a fixed network of 19 compare-exchanges
  // (Knuth, TAOCP 5.3.4, checked on all 0-1 inputs): constant indices only, so that the array
  // lives in registers (a data-indexed local array and a bubble sort made it memory, the raster
  // pass's fragments several times slower on lavapipe). The sums are the same as sorting all.
  float r[8];
  for (int k = 0; k < 4; ++k) {
    float r0, r1;
    const int n = rootsInside(k < 3 ? edge[k] : area2, lo, hi, r0, r1);
    r[2 * k] = n > 0 ? r0 : hi;
    r[2 * k + 1] = n > 1 ? r1 : hi;
  }
  exchange(r[0], r[2]), exchange(r[1], r[3]), exchange(r[4], r[6]), exchange(r[5], r[7]);
  exchange(r[0], r[4]), exchange(r[1], r[5]), exchange(r[2], r[6]), exchange(r[3], r[7]);
  exchange(r[0], r[1]), exchange(r[2], r[3]), exchange(r[4], r[5]), exchange(r[6], r[7]);
  exchange(r[2], r[4]), exchange(r[3], r[5]), exchange(r[1], r[4]), exchange(r[3], r[6]);
  exchange(r[1], r[2]), exchange(r[3], r[4]), exchange(r[5], r[6]);
  const vec3 flux2 = 2.0 * beam.flux.xyz / cos_mean;
  const vec3 scatter = U.scattering.xyz * henyeyGreenstein(dot(mean_w, -v), U.scattering.w);
  const float a_exit = abs(dot(cross(beam.x[1].xyz - beam.x[0].xyz, beam.x[2].xyz - beam.x[0].xyz), d));
  // The intervals inside the beam found first, by the cheap tests alone, then the integrals of
  // the first two; a ray with more (one crossing a folded beam more than twice: rare) integrates
  // them all again in order, so that every sum is the one the loop over the intervals gives. (In
  // a SIMD core the lanes differ in which of the nine intervals are inside, and integrating in
  // that loop made every lane pay for each interval any lane had: most of the raster pass's time.)
  float in0[2] = float[2](0.0, 0.0), in1[2] = float[2](0.0, 0.0), in_a[2] = float[2](0.0, 0.0);
  int inside_count = 0;
  for (int c = 0; c < 9; ++c) {
    const float s0 = c == 0 ? lo : r[c - 1], s1 = c == 8 ? hi : r[c];
    float a;
    if (!insideInterval(s0, s1, edge, area2, a_exit, a)) continue;
    if (inside_count == 0) in0[0] = s0, in1[0] = s1, in_a[0] = a;
    if (inside_count == 1) in0[1] = s0, in1[1] = s1, in_a[1] = a;
    ++inside_count;
  }
  vec3 sum = vec3(0.0);
  for (int k = 0; k < 2; ++k)
    if (k < inside_count) sum += intervalInscatter(in0[k], in1[k], in_a[k], o, v, area2, mean_x, mean_w, medium_start, flux2, scatter);
  if (inside_count > 2) {
    sum = vec3(0.0);
    for (int c = 0; c < 9; ++c) {
      const float s0 = c == 0 ? lo : r[c - 1], s1 = c == 8 ? hi : r[c];
      float a;
      if (insideInterval(s0, s1, edge, area2, a_exit, a))
        sum += intervalInscatter(s0, s1, a, o, v, area2, mean_x, mean_w, medium_start, flux2, scatter);
    }
  }
  return sum;
}

// Whether point p lies in the beam's convex footprint, within 1/64 pixel (footprintRow()'s margin).
bool inFootprint(const Beam beam, const vec2 p) {
  const int n = int(beam.flux.w);
  if (n < 3) return true;
  for (int c = 0; c < n; ++c) {
    const int e = (c + 1) % n;
    const vec4 hc = beam.hull[c / 2], he = beam.hull[e / 2];
    const vec2 a = (c & 1) == 0 ? hc.xy : hc.zw, b = (e & 1) == 0 ? he.xy : he.zw;
    const vec2 ab = b - a, ap = p - a;
    if (ab.x * ap.y - ab.y * ap.x < -(1.0 / 64.0) * length(ab)) return false;
  }
  return true;
}

// The pixel-centre ray of pixel px, clipped to the medium (from m0) and to the reach: its
// direction v and its interval [a, b] there; false where it has none.
bool pixelRay(ivec2 px, out vec3 v, out float a, out float b, out float m0) {
  const int res = int(U.forward.w);
  const float xs = (2.0 * (float(px.x) + 0.5) / float(res) - 1.0) * U.eye.w;
  const float ys = (1.0 - 2.0 * (float(px.y) + 0.5) / float(res)) * U.eye.w;
  v = normalize(U.forward.xyz + xs * U.right.xyz + ys * U.up.xyz);
  m0 = 0.0;
  float m1 = 1e30, v0, v1;
  a = 0.0, b = -1.0;
  if (!regionClip(U.eye.xyz, v, m0, m1) || !sphereInterval(U.eye.xyz, v, U.reach.xyz, U.reach.w, v0, v1)) return false;
  a = max(m0, v0), b = min(m1, v1);
  return a < b;
}

// Whether beam k may light pixel px: inside its screen box and its convex footprint.
bool beamCovers(uint k, ivec2 px) {
  const vec4 r = beams[k].rect;
  if (float(px.x) < r.x || float(px.x) > r.y || float(px.y) < r.z || float(px.y) > r.w) return false;
  return inFootprint(beams[k], vec2(px) + 0.5);
}
