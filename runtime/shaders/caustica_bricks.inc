// Caustica: sampling the cooked sparse layout of a `vdb` volume on the GPU (SPEC.md "Sparse
// payload"), written once for GLSL and HLSL (caustica_bricks.glsl and .hlsl include it after
// their language's caustica_glsl.inc / caustica_hlsl.inc). The same code as
// runtime/src/brick_volume.cpp, with the constants of formats/include/caustica/format/brick_layout.h;
// tests/test_sparse.cpp checks that both agree and tests/test_gpu_lookup.cpp runs both languages.
//
// Before including, define the function that reads the payloads' 32-bit words:
//   uint cb_word(uint index);   // little-endian word `index` of the buffer holding the payloads
// then call cb_sample_at(base, slots_per_axis, encoding, v, rgb, dir) with `base` the word offset
// of the light sample's payload in that buffer (several samples share one buffer; the frame's
// CausticaFrame.base, caustica_lookup.glsl) and v in fine-cell units, cell centres on integers;
// cb_sample(...) is the same at base 0. Payloads are at most 4 GiB (byte offsets are uint).

CAUSTICA_CONST_UINT CB_BRICK_LOG2 = 3u;
CAUSTICA_CONST_UINT CB_BRICK_EDGE = 8u;
CAUSTICA_CONST_UINT CB_BRICK_CELLS = 512u;
CAUSTICA_CONST_UINT CB_EMPTY_SLOT = 0xFFFFFFFFu;
CAUSTICA_CONST_UINT CB_SLOT_BRICK_BITS = 28u;
CAUSTICA_CONST_UINT CB_SLOT_BRICK_MASK = 0x0FFFFFFFu;
CAUSTICA_CONST_UINT CB_HEADER_BYTES = 16u;
CAUSTICA_CONST_UINT CB_FLOAT32_RGB_OCT16 = 1u;  // 16-byte cells: 3 x f32, 2 x u16
CAUSTICA_CONST_UINT CB_HALF_RGB_OCT16 = 2u;     // 10-byte cells: 3 x f16, 2 x u16
CAUSTICA_CONST_UINT CB_RGB9E5_OCT16 = 3u;       //  8-byte cells: shared-exponent RGB, 2 x u16

uint cb_cellBytes(uint encoding) { return encoding == CB_HALF_RGB_OCT16 ? 10u : encoding == CB_RGB9E5_OCT16 ? 8u : 16u; }

uint cb_dataOffset(uint slots) { return (CB_HEADER_BYTES + 4u * slots * slots * slots + 15u) / 16u * 16u; }

uint cb_u16(uint base, uint byte_offset) {
  const uint w = cb_word(base + (byte_offset >> 2));
  return (byte_offset & 2u) != 0u ? (w >> 16) : (w & 0xFFFFu);
}

uint cb_slot(uint base, uint slots, uvec3 b) { return cb_word(base + (CB_HEADER_BYTES >> 2) + (b.z * slots + b.y) * slots + b.x); }

void cb_cell(uint base, uint encoding, uint data_offset, uint cell, out vec3 rgb, out uvec2 dir) {
  const uint at = data_offset + cell * cb_cellBytes(encoding);
  if (encoding == CB_HALF_RGB_OCT16) {
    rgb = vec3(CAUSTICA_HALF_TO_FLOAT(cb_u16(base, at)), CAUSTICA_HALF_TO_FLOAT(cb_u16(base, at + 2u)), CAUSTICA_HALF_TO_FLOAT(cb_u16(base, at + 4u)));
    dir = uvec2(cb_u16(base, at + 6u), cb_u16(base, at + 8u));
  } else if (encoding == CB_RGB9E5_OCT16) {
    const uint v = cb_word(base + (at >> 2));
    const float scale = exp2(float(int(v >> 27)) - 24.0);
    rgb = vec3(float(v & 0x1FFu), float((v >> 9) & 0x1FFu), float((v >> 18) & 0x1FFu)) * scale;
    const uint d = cb_word(base + (at >> 2) + 1u);
    dir = uvec2(d & 0xFFFFu, d >> 16);
  } else {
    rgb = vec3(CAUSTICA_BITS_TO_FLOAT(cb_word(base + (at >> 2))), CAUSTICA_BITS_TO_FLOAT(cb_word(base + (at >> 2) + 1u)), CAUSTICA_BITS_TO_FLOAT(cb_word(base + (at >> 2) + 2u)));
    const uint d = cb_word(base + (at >> 2) + 3u);
    dir = uvec2(d & 0xFFFFu, d >> 16);
  }
}

vec3 cb_octahedral(uvec2 e) {
  const float x = float(e.x) * (2.0 / 65535.0) - 1.0;
  const float y = float(e.y) * (2.0 / 65535.0) - 1.0;
  const float z = 1.0 - abs(x) - abs(y);
  const float t = max(-z, 0.0);
  return vec3(x >= 0.0 ? x - t : x + t, y >= 0.0 ? y - t : y + t, z);
}

bool cb_brickCell(uint base, uint slots, uint encoding, ivec3 f, out vec3 rgb, out uvec2 dir) {
  rgb = vec3(0.0, 0.0, 0.0);
  dir = uvec2(0u, 0u);
  const ivec3 b = f >> int(CB_BRICK_LOG2);
  const uint e = cb_slot(base, slots, uvec3(b));
  if (e == CB_EMPTY_SLOT) return false;
  const int l = int(e >> CB_SLOT_BRICK_BITS);
  const ivec3 local = (f >> l) - ((b >> l) << int(CB_BRICK_LOG2));
  const uint cell = (e & CB_SLOT_BRICK_MASK) * CB_BRICK_CELLS + uint((local.z * int(CB_BRICK_EDGE) + local.y) * int(CB_BRICK_EDGE) + local.x);
  cb_cell(base, encoding, cb_dataOffset(slots), cell, rgb, dir);
  return true;
}

void cb_sample_at(uint base, uint slots, uint encoding, vec3 v, out vec3 rgb, out vec3 dir) {
  rgb = vec3(0.0, 0.0, 0.0);
  dir = vec3(0.0, 0.0, 0.0);
  const int n = int(slots * CB_BRICK_EDGE);
  const vec3 q = v + 0.5;
  if (!(q.x >= 0.0 && q.y >= 0.0 && q.z >= 0.0 && q.x <= float(n) && q.y <= float(n) && q.z <= float(n))) return;
  const ivec3 f = min(ivec3(q), ivec3(n - 1, n - 1, n - 1));
  const uint e = cb_slot(base, slots, uvec3(f >> int(CB_BRICK_LOG2)));
  if (e == CB_EMPTY_SLOT) {
    const ivec3 slot_lo = (f >> int(CB_BRICK_LOG2)) * int(CB_BRICK_EDGE);
    const vec3 lo = floor(v);
    const vec3 hi = vec3(slot_lo + ivec3(int(CB_BRICK_EDGE) - 1, int(CB_BRICK_EDGE) - 1, int(CB_BRICK_EDGE) - 1)), lo_s = vec3(slot_lo);
    if (lo.x >= lo_s.x && lo.y >= lo_s.y && lo.z >= lo_s.z && lo.x + 1.0 <= hi.x && lo.y + 1.0 <= hi.y && lo.z + 1.0 <= hi.z) return;
  }
  const int l = e == CB_EMPTY_SLOT ? 0 : int(e >> CB_SLOT_BRICK_BITS), s = 1 << l, nl = n >> l;
  const vec3 u = q / float(s) - 0.5;
  const vec3 u0 = floor(u);
  const vec3 t = u - u0;
  for (int k = 0; k < 8; ++k) {
    const ivec3 d = ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    const ivec3 c = clamp(ivec3(u0) + d, ivec3(0, 0, 0), ivec3(nl - 1, nl - 1, nl - 1));
    vec3 crgb;
    uvec2 cdir;
    if (!cb_brickCell(base, slots, encoding, c * s + (s >> 1), crgb, cdir)) continue;
    const vec3 wv = CAUSTICA_MIX(vec3(1.0, 1.0, 1.0) - t, t, vec3(d));
    const float w = wv.x * wv.y * wv.z;
    rgb += w * crgb;
    dir += (w * (crgb.x + crgb.y + crgb.z) * (1.0 / 3.0)) * cb_octahedral(cdir);
  }
}

void cb_sample(uint slots, uint encoding, vec3 v, out vec3 rgb, out vec3 dir) { cb_sample_at(0u, slots, encoding, v, rgb, dir); }
