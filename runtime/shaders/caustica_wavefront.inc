// Caustica: a wavefront light sample evaluated at a point on the GPU, written once for GLSL and
// HLSL (caustica_lookup.inc includes it for CAUSTICA_WAVEFRONT):
// wavefrontValue() of runtime/src/wavefront_lookup.cpp line for line, on the payload bytes of
// formats/SPEC.md "Wavefront payload" read through cb_word(), each sample at a word offset
// `base` of the caller's buffer. The flux density of every beam (ray-grid triangle of one path,
// ghost beams included) whose footprint on the plane through p holds p ([000] eq. 8-10 as a flux
// splat), found through the sample's tree of frustum and cone nodes, its rays moved to the light
// by their derivatives. Payloads are at most 4 GiB (byte offsets are uint).
//
// Ray records are 16 or 32 bytes plus 14 of derivatives, so they are not word aligned: every
// field is read through cw_u8 / cw_u16 / cw_u32 at a byte offset.

#include "caustica_ray_grid.inc"

CAUSTICA_CONST_UINT CW_NO_RAYS = 0xFFFFFFFFu;
CAUSTICA_CONST_UINT CW_STACK = 64u;  // format::kWaveStackSize: the reader refuses trees that need more

uint cw_u8(uint base, uint at) { return (cb_word(base + (at >> 2u)) >> (8u * (at & 3u))) & 0xFFu; }
uint cw_u16(uint base, uint at) {
  if ((at & 3u) == 3u) return cw_u8(base, at) | (cw_u8(base, at + 1u) << 8u);
  return (cb_word(base + (at >> 2u)) >> (8u * (at & 3u))) & 0xFFFFu;
}
uint cw_u32(uint base, uint at) {
  if ((at & 3u) == 0u) return cb_word(base + (at >> 2u));
  return cw_u16(base, at) | (cw_u16(base, at + 2u) << 16u);
}
float cw_f32(uint base, uint at) { return CAUSTICA_BITS_TO_FLOAT(cw_u32(base, at)); }
float cw_half(uint base, uint at) { return CAUSTICA_HALF_TO_FLOAT(cw_u16(base, at)); }
vec3 cw_f32x3(uint base, uint at) { return vec3(cw_f32(base, at), cw_f32(base, at + 4u), cw_f32(base, at + 8u)); }

// The payload's header and one sheet's arrays (byte offsets from the payload's start).
struct CwPayload {
  uint base, rays, sheets, derivatives, encoding, ray_bytes, ghost_bytes;
  float scale;
};
struct CwSheet {
  uint blocks, records, nodes, ghost_blocks, ghosts;
};
CwPayload cw_payload(uint base, uint encoding) {
  CwPayload w;
  w.base = base;
  w.rays = cw_u32(base, 0u);
  w.sheets = min(cw_u32(base, 4u), 4u);
  w.derivatives = cw_u32(base, 8u) & 1u;
  w.scale = cw_f32(base, 12u);
  w.encoding = encoding;
  const uint record = encoding == 1u ? 32u : 16u;
  w.ray_bytes = record + (w.derivatives != 0u ? 14u : 0u);
  w.ghost_bytes = record + 4u;
  return w;
}
CwSheet cw_sheet(CwPayload w, uint s) {
  const uint at = 32u + 64u * s + 16u;  // the u64 offsets' low words
  CwSheet h;
  h.blocks = cw_u32(w.base, at + 8u);
  h.records = cw_u32(w.base, at + 16u);
  h.nodes = cw_u32(w.base, at + 24u);
  h.ghost_blocks = cw_u32(w.base, at + 32u);
  h.ghosts = cw_u32(w.base, at + 40u);
  return h;
}

// WavefrontPayload::record(): ray (i, j)'s record, or CW_NO_RAYS.
uint cw_record(CwPayload w, CwSheet h, uint i, uint j) {
  const uint B = (w.rays + 3u) / 4u;
  const uint entry = h.blocks + 8u * ((j / 4u) * B + i / 4u);
  const uint first = cw_u32(w.base, entry), mask = cw_u16(w.base, entry + 4u);
  const uint bit = (j % 4u) * 4u + (i % 4u);
  if (first == CW_NO_RAYS || ((mask >> bit) & 1u) == 0u) return CW_NO_RAYS;
  return h.records + w.ray_bytes * (first + CAUSTICA_POPCOUNT(mask & ((1u << bit) - 1u)));
}
uint cw_signature(CwPayload w, uint record) { return cw_u16(w.base, record + (w.encoding == 1u ? 30u : 14u)); }

// WavefrontPayload::ghost(): the ghost of signature index `sig` at ray (i, j), or CW_NO_RAYS.
uint cw_ghost(CwPayload w, CwSheet h, uint i, uint j, uint sig) {
  const uint B = (w.rays + 3u) / 4u;
  const uint entry = h.ghost_blocks + 8u * ((j / 4u) * B + i / 4u);
  const uint first = cw_u32(w.base, entry);
  if (first == CW_NO_RAYS) return CW_NO_RAYS;
  const uint count = cw_u16(w.base, entry + 4u);
  const uint key = ((((j % 4u) * 4u + (i % 4u)) << 16u) | sig);
  const uint suffix = w.ghost_bytes - 4u, at0 = h.ghosts + w.ghost_bytes * first;
  uint lo = 0u, hi = count;
  while (lo < hi) {
    const uint mid = (lo + hi) / 2u, g = at0 + w.ghost_bytes * mid;
    if (((cw_u8(w.base, g + suffix) << 16u) | cw_signature(w, g)) < key) lo = mid + 1u; else hi = mid;
  }
  if (lo == count) return CW_NO_RAYS;
  const uint g = at0 + w.ghost_bytes * lo;
  return ((cw_u8(w.base, g + suffix) << 16u) | cw_signature(w, g)) == key ? g : CW_NO_RAYS;
}

vec3 cw_transmittance(CwPayload w, uint record) {
  if (w.encoding == 1u) return vec3(cw_half(w.base, record + 24u), cw_half(w.base, record + 26u), cw_half(w.base, record + 28u));
  const uint v = cw_u32(w.base, record + 10u);
  const float scale = exp2(float(int(v >> 27u)) - 24.0);
  return vec3(float(v & 0x1FFu), float((v >> 9u) & 0x1FFu), float((v >> 18u) & 0x1FFu)) * scale;
}

// moveWaveRay(): the record decoded and, with `predict`, moved by the derivatives `moves_with`
// holds (a ghost moves with a ray of its path), each move clamped to 1.5 times the rigid rotation's.
void cw_ray(CwPayload w, uint record, uint moves_with, vec2 a, bool predict, out vec3 x, out vec3 dir) {
  if (w.encoding == 1u) {
    x = cw_f32x3(w.base, record);
    dir = cw_f32x3(w.base, record + 12u);
  } else {
    const float s = w.scale;
    x = vec3(s * (float(cw_u16(w.base, record)) * (1.0 / 32767.5) - 1.0), s * (float(cw_u16(w.base, record + 2u)) * (1.0 / 32767.5) - 1.0),
             s * (float(cw_u16(w.base, record + 4u)) * (1.0 / 32767.5) - 1.0));
    const float ox = float(cw_u16(w.base, record + 6u)) * (2.0 / 65535.0) - 1.0;
    const float oy = float(cw_u16(w.base, record + 8u)) * (2.0 / 65535.0) - 1.0;
    const float oz = 1.0 - abs(ox) - abs(oy);
    const float t = max(-oz, 0.0);
    dir = normalize(vec3(ox >= 0.0 ? ox - t : ox + t, oy >= 0.0 ? oy - t : oy + t, oz));
  }
  if (!predict) return;
  const uint d = moves_with + (w.encoding == 1u ? 32u : 16u);
  const float sx = (w.scale / 127.0) * exp2(float(int(cw_u8(w.base, d))) - 128.0);
  const float sw = (1.0 / 127.0) * exp2(float(int(cw_u8(w.base, d + 1u))) - 128.0);
  float m[12];
  for (uint k = 0u; k < 12u; ++k) m[k] = float(int(cw_u8(w.base, d + 2u + k) << 24u) >> 24);  // int8
  vec3 dx = sx * (a.x * vec3(m[0], m[1], m[2]) + a.y * vec3(m[3], m[4], m[5]));
  vec3 dw = sw * (a.x * vec3(m[6], m[7], m[8]) + a.y * vec3(m[9], m[10], m[11]));
  const float a_len = length(a);
  const float lx = length(dx), lw = length(dw), cx = 1.5 * a_len * w.scale, cw = 1.5 * a_len;
  if (lx > cx) dx *= cx / lx;
  if (lw > cw) dw *= cw / lw;
  x += dx;
  dir = normalize(dir + dw);
}

// PointReceiver: the plane through p with normal n, its frame, and where a ray crosses it.
struct CwReceiver {
  vec3 p, normal, right, up;
};
CwReceiver cw_receiver(vec3 p, vec3 n) {
  CwReceiver r;
  r.p = p;
  r.normal = n / length(n);
  const vec3 up_hint = abs(r.normal.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  r.right = normalize(cross(up_hint, r.normal));
  r.up = cross(r.normal, r.right);
  return r;
}
bool cw_crossing(CwReceiver r, vec3 origin, vec3 dir, out vec2 q) {
  q = vec2(0.0, 0.0);
  const float den = dot(dir, r.normal);
  if (!(den < 0.0)) return false;
  const float lambda = dot(r.p - origin, r.normal) / den;
  if (!(lambda > 0.0)) return false;
  const vec3 d = origin + lambda * dir - r.p;
  q = vec2(dot(d, r.right), dot(d, r.up));
  return true;
}

// footprintHoldsOrigin(): the origin inside the footprint q (top-left rule); area2 twice its signed area.
bool cw_holds_origin(vec2 q0, vec2 q1, vec2 q2, out float area2) {
  area2 = (q1.x - q0.x) * (q2.y - q0.y) - (q2.x - q0.x) * (q1.y - q0.y);
  if (area2 == 0.0) return false;
  vec2 q[3];
  q[0] = q0;
  q[1] = area2 < 0.0 ? q2 : q1;
  q[2] = area2 < 0.0 ? q1 : q2;
  bool inside = true;
  for (uint e = 0u; e < 3u; ++e) {
    const vec2 a = q[(e + 1u) % 3u], b = q[(e + 2u) % 3u];
    const float f = (b.x - a.x) * (0.0 - a.y) - (b.y - a.y) * (0.0 - a.x);
    inside = inside && (f > 0.0 || (f == 0.0 && cw_owns_edge(a, b)));
  }
  return inside;
}

// A node (format/wavefront_layout.h "WaveNode") and whether p may lie in one of its beams
// (nodeMayHold() / frustumMayHold(), the bounds grown for the derivative moves).
bool cw_node_may_hold(CwPayload w, uint node, vec3 p, vec3 n, float a_len) {
  const vec3 centre = cw_f32x3(w.base, node);
  const uint kind = cw_u8(w.base, node + 44u);
  const float dx_max = cw_half(w.base, node + 36u), dw_max = cw_half(w.base, node + 38u);
  if ((kind & 2u) != 0u) {
    // Frustum: the frame of its axis (waveFrustumFrame), four tilted half-spaces and a back plane.
    const vec3 axis = vec3(cw_half(w.base, node + 12u), cw_half(w.base, node + 14u), cw_half(w.base, node + 16u));
    const vec3 fa = axis / length(axis);
    const vec3 ref = abs(fa.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    const vec3 e1 = normalize(vec3(fa.y * ref.z - fa.z * ref.y, fa.z * ref.x - fa.x * ref.z, fa.x * ref.y - fa.y * ref.x));
    const vec3 e2 = vec3(fa.y * e1.z - fa.z * e1.y, fa.z * e1.x - fa.x * e1.z, fa.x * e1.y - fa.y * e1.x);
    const vec3 v = p - centre;
    const float eps = 1e-4 * w.scale;
    const float z = dot(v, fa), y1 = dot(v, e1), y2 = dot(v, e2);
    float y[4], slope[4], offset[4];
    y[0] = y1, y[1] = -y1, y[2] = y2, y[3] = -y2;
    for (uint k = 0u; k < 4u; ++k) slope[k] = cw_half(w.base, node + 20u + 2u * k), offset[k] = cw_half(w.base, node + 28u + 2u * k) * w.scale;
    float D = 0.0;
    if (a_len > 0.0) {
      D = a_len * min(dx_max, 1.5 * w.scale);
      const float phi = 1.5707963 * a_len * min(dw_max, 1.5);
      const float A1 = max(abs(slope[0]), abs(slope[1])), A2 = max(abs(slope[2]), abs(slope[3]));
      const float c_min = 1.0 / sqrt(1.0 + A1 * A1 + A2 * A2);
      if (phi >= 0.9 * c_min) return true;
      for (uint k = 0u; k < 4u; ++k) {
        slope[k] += phi * (1.0 + (k < 2u ? A1 : A2)) / (c_min - phi);
        offset[k] += D * (1.0 + abs(slope[k]));
      }
    }
    if (z < -D - eps) return false;
    for (uint k = 0u; k < 4u; ++k)
      if (y[k] > offset[k] + slope[k] * z + eps) return false;
    const float m1 = dot(e1, n), m2 = dot(e2, n);
    const float least = dot(fa, n) + (m1 >= 0.0 ? -slope[1] * m1 : slope[0] * m1) + (m2 >= 0.0 ? -slope[3] * m2 : slope[2] * m2);
    return least < 1e-5;
  }
  // Cone: within `radius` of the (convex) cone of half-angle < 90 degrees, widened for the moves.
  float radius = cw_f32(w.base, node + 12u);
  if (radius < 0.0) return false;  // empty
  const vec3 axis = cw_f32x3(w.base, node + 16u);
  float c = cw_f32(w.base, node + 28u), s = cw_f32(w.base, node + 32u);
  if (a_len > 0.0) {
    radius += a_len * min(dx_max, 1.5 * w.scale);
    const float t = 1.5707963 * a_len * min(dw_max, 1.5);
    if (t >= 1.2) return true;
    const float ct = 1.0 - 0.5 * t * t;
    const float c2 = c * ct - s * t, s2 = s * ct + c * t;
    const float l = sqrt(c2 * c2 + s2 * s2);
    c = c2 / l, s = s2 / l;
  }
  if (!(c > 0.0)) return true;
  if (dot(axis, n) >= s + 1e-5) return false;
  // distanceToCone()
  const vec3 v = p - centre;
  const float zc = dot(v, axis);
  const float r = sqrt(max(0.0, dot(v, v) - zc * zc));
  const float outside = r * c - zc * s;
  float dist = 0.0;
  if (outside > 0.0) dist = zc * c + r * s > 0.0 ? outside : length(v);
  return dist <= radius;
}

// One ray of a leaf's 5 x 5 patch as the leaf's beams see it.
struct CwPatchRay {
  uint record, signature;
  bool crosses;
  vec2 q;
};

// leafValue(): the flux density at p of leaf (bx, by)'s beams (of path `only`; 0: every path).
vec3 cw_leaf_value(CwPayload w, CwSheet h, uint bx, uint by, uint only, CwReceiver at, vec2 a, bool predict, float tri_flux) {
  const uint i0 = bx * 4u, j0 = by * 4u;
  const uint ni = min(5u, w.rays - i0), nj = min(5u, w.rays - j0);
  CwPatchRay ray_at[25];
  for (uint k = 0u; k < 25u; ++k) ray_at[k].record = CW_NO_RAYS, ray_at[k].signature = 0u, ray_at[k].crosses = false, ray_at[k].q = vec2(0.0, 0.0);
  for (uint dj = 0u; dj < nj; ++dj)
    for (uint di = 0u; di < ni; ++di) {
      const uint rec = cw_record(w, h, i0 + di, j0 + dj);
      if (rec == CW_NO_RAYS) continue;
      const uint k = dj * 5u + di;
      ray_at[k].record = rec;
      ray_at[k].signature = cw_signature(w, rec);
      if (only == 0u || ray_at[k].signature == only) {
        vec3 x, dir;
        cw_ray(w, rec, rec, a, predict, x, dir);
        vec2 q;
        ray_at[k].crosses = cw_crossing(at, x, dir, q);
        ray_at[k].q = q;
      }
    }
  vec3 sum = vec3(0.0, 0.0, 0.0);
  for (uint dj = 0u; dj + 1u < nj; ++dj)
    for (uint di = 0u; di + 1u < ni; ++di)
      for (uint t = 0u; t < 2u; ++t) {
        // The cell's triangles (caustica_ray_grid.inc).
        uint vi[3], vj[3];
        CwPatchRay r[3];
        for (uint c = 0u; c < 3u; ++c) {
          vi[c] = di + cw_corner_di(t, c), vj[c] = dj + cw_corner_dj(t, c);
          r[c] = ray_at[vj[c] * 5u + vi[c]];
        }
        if (cw_is_beam(r[0].signature, r[1].signature, r[2].signature)) {
          if (only != 0u && r[0].signature != only) continue;
          float area2;
          if (r[0].crosses && r[1].crosses && r[2].crosses && cw_holds_origin(r[0].q, r[1].q, r[2].q, area2))
            sum += tri_flux * (cw_transmittance(w, r[0].record) + cw_transmittance(w, r[1].record) + cw_transmittance(w, r[2].record)) /
                   3.0 / (0.5 * abs(area2));
          continue;
        }
        // Each path among the triangle's rays once: its rays, and ghosts where a vertex is on another.
        for (uint aa = 0u; aa < 3u; ++aa) {
          const uint sig = r[aa].signature;
          if (!cw_first_of_path(r[0].signature, r[1].signature, r[2].signature, aa) || (only != 0u && sig != only)) continue;
          CwPatchRay m[3];
          uint real = 0u;
          bool whole = true;
          for (uint c = 0u; c < 3u && whole; ++c) {
            if (r[c].signature == sig) {
              m[c] = r[c];
              ++real;
              continue;
            }
            const uint g = cw_ghost(w, h, i0 + vi[c], j0 + vj[c], sig);
            if (g == CW_NO_RAYS) {
              whole = false;
              continue;
            }
            vec3 x, dir;
            cw_ray(w, g, r[aa].record, a, predict, x, dir);
            vec2 q;
            m[c].record = g, m[c].signature = sig;
            m[c].crosses = cw_crossing(at, x, dir, q);
            m[c].q = q;
          }
          if (!whole) continue;
          float area2;
          if (m[0].crosses && m[1].crosses && m[2].crosses && cw_holds_origin(m[0].q, m[1].q, m[2].q, area2))
            sum += (float(real) / 3.0) * tri_flux *
                   (cw_transmittance(w, m[0].record) + cw_transmittance(w, m[1].record) + cw_transmittance(w, m[2].record)) / 3.0 /
                   (0.5 * abs(area2));
        }
      }
  return sum;
}

// wavefrontValue(): E/E0 of the sample whose payload starts at word `base`, at p (relative to O
// in the sample's frame) with normal n, its rays moved by the angles a; every sheet summed.
vec3 cw_value(uint base, uint encoding, vec3 p, vec3 n, vec2 a, float spacing) {
  const CwPayload w = cw_payload(base, encoding);
  if (!(length(n) > 0.0)) return vec3(0.0, 0.0, 0.0);
  const CwReceiver at = cw_receiver(p, n);
  const bool predict = w.derivatives != 0u && (a.x != 0.0 || a.y != 0.0);
  const float a_len = predict ? length(a) : 0.0;
  const uint B = (w.rays + 3u) / 4u;
  const float tri_flux = 0.5 * spacing * spacing;
  vec3 sum = vec3(0.0, 0.0, 0.0);
  for (uint s = 0u; s < w.sheets; ++s) {
    const CwSheet h = cw_sheet(w, s);
    uint stack[CW_STACK];
    uint top = 0u;
    stack[top++] = 0u;
    while (top > 0u) {
      const uint node = h.nodes + 48u * stack[--top];
      if (!cw_node_may_hold(w, node, p, n, a_len)) continue;
      const uint link = cw_u32(w.base, node + 40u);
      if ((cw_u8(w.base, node + 44u) & 1u) != 0u) {
        sum += cw_leaf_value(w, h, link % B, link / B, cw_u16(w.base, node + 46u), at, a, predict, tri_flux);
        continue;
      }
      const uint children = cw_u8(w.base, node + 45u);
      for (uint c = 0u; c < children && top < CW_STACK; ++c) stack[top++] = link + c;
    }
  }
  return sum;
}
