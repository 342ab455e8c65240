// Caustica: sampling the cooked sparse layout of a `vdb` volume on the GPU (SPEC.md "Sparse
// payload"). The same code as runtime/src/brick_volume.cpp, with the constants of
// formats/include/caustica/format/brick_layout.h; tests/test_sparse.cpp checks that both agree.
//
// Before including this file, define the function that reads the payloads' 32-bit words:
//   uint cb_word(uint index);   // little-endian word `index` of the buffer holding the payloads
// then call cb_sample_at(base, slots_per_axis, encoding, v, rgb, dir) with `base` the word offset
// of the light sample's payload in that buffer (several samples share one buffer; the frame's
// CausticaFrame.base, caustica_lookup.glsl) and v in fine-cell units, cell centres on integers;
// cb_sample(...) is the same at base 0. Payloads are at most 4 GiB (byte offsets are uint).

const uint CB_BRICK_LOG2 = 3u;
const uint CB_BRICK_EDGE = 8u;
const uint CB_BRICK_CELLS = 512u;
const uint CB_EMPTY_SLOT = 0xFFFFFFFFu;
const uint CB_SLOT_BRICK_BITS = 28u;
const uint CB_SLOT_BRICK_MASK = 0x0FFFFFFFu;
const uint CB_HEADER_BYTES = 16u;
const uint CB_FLOAT32_RGB_OCT16 = 1u;  // 16-byte cells: 3 x f32, 2 x u16
const uint CB_HALF_RGB_OCT16 = 2u;     // 10-byte cells: 3 x f16, 2 x u16
const uint CB_RGB9E5_OCT16 = 3u;       //  8-byte cells: shared-exponent RGB, 2 x u16

uint cb_cellBytes(uint encoding) {
  return encoding == CB_HALF_RGB_OCT16 ? 10u : encoding == CB_RGB9E5_OCT16 ? 8u : 16u;
}

// The first brick's byte offset: header and index, rounded up to 16 bytes.
uint cb_dataOffset(uint slots) { return (CB_HEADER_BYTES + 4u * slots * slots * slots + 15u) / 16u * 16u; }

uint cb_u16(uint base, uint byte_offset) {  // byte_offset is even
  const uint w = cb_word(base + (byte_offset >> 2));
  return (byte_offset & 2u) != 0u ? (w >> 16) : (w & 0xFFFFu);
}

uint cb_slot(uint base, uint slots, uvec3 b) { return cb_word(base + (CB_HEADER_BYTES >> 2) + (b.z * slots + b.y) * slots + b.x); }

// One cell of the brick data: g per channel and the octahedral direction's two codes.
void cb_cell(uint base, uint encoding, uint data_offset, uint cell, out vec3 rgb, out uvec2 dir) {
  const uint at = data_offset + cell * cb_cellBytes(encoding);
  if (encoding == CB_HALF_RGB_OCT16) {
    rgb = vec3(unpackHalf2x16(cb_u16(base, at)).x, unpackHalf2x16(cb_u16(base, at + 2u)).x, unpackHalf2x16(cb_u16(base, at + 4u)).x);
    dir = uvec2(cb_u16(base, at + 6u), cb_u16(base, at + 8u));
  } else if (encoding == CB_RGB9E5_OCT16) {
    const uint v = cb_word(base + (at >> 2));
    const float scale = exp2(float(int(v >> 27)) - 24.0);  // 2^(e - 15 - 9)
    rgb = vec3(float(v & 0x1FFu), float((v >> 9) & 0x1FFu), float((v >> 18) & 0x1FFu)) * scale;
    const uint d = cb_word(base + (at >> 2) + 1u);
    dir = uvec2(d & 0xFFFFu, d >> 16);
  } else {
    rgb = vec3(uintBitsToFloat(cb_word(base + (at >> 2))), uintBitsToFloat(cb_word(base + (at >> 2) + 1u)), uintBitsToFloat(cb_word(base + (at >> 2) + 2u)));
    const uint d = cb_word(base + (at >> 2) + 3u);
    dir = uvec2(d & 0xFFFFu, d >> 16);
  }
}

// runtime/include/caustica/octahedral.h: decodeOctahedral.
vec3 cb_octahedral(uvec2 e) {
  const float x = float(e.x) * (2.0 / 65535.0) - 1.0;
  const float y = float(e.y) * (2.0 / 65535.0) - 1.0;
  const float z = 1.0 - abs(x) - abs(y);
  const float t = max(-z, 0.0);
  return vec3(x >= 0.0 ? x - t : x + t, y >= 0.0 ? y - t : y + t, z);
}

// brickCell(): the stored cell holding fine cell f, at its brick's level; false where empty.
bool cb_brickCell(uint base, uint slots, uint encoding, ivec3 f, out vec3 rgb, out uvec2 dir) {
  rgb = vec3(0.0);
  dir = uvec2(0u);
  const ivec3 b = f >> int(CB_BRICK_LOG2);
  const uint e = cb_slot(base, slots, uvec3(b));
  if (e == CB_EMPTY_SLOT) return false;
  const int l = int(e >> CB_SLOT_BRICK_BITS);
  const ivec3 local = (f >> l) - ((b >> l) << int(CB_BRICK_LOG2));
  const uint cell = (e & CB_SLOT_BRICK_MASK) * CB_BRICK_CELLS + uint((local.z * int(CB_BRICK_EDGE) + local.y) * int(CB_BRICK_EDGE) + local.x);
  cb_cell(base, encoding, cb_dataOffset(slots), cell, rgb, dir);
  return true;
}

// sampleBricks(): trilinear on the lattice of the brick holding v (the fine one near an empty
// slot's faces); rgb is g, dir the
// luminance-weighted direction sum (unnormalised).
void cb_sample_at(uint base, uint slots, uint encoding, vec3 v, out vec3 rgb, out vec3 dir) {
  rgb = vec3(0.0);
  dir = vec3(0.0);
  const int n = int(slots * CB_BRICK_EDGE);
  const vec3 q = v + 0.5;
  if (!(all(greaterThanEqual(q, vec3(0.0))) && all(lessThanEqual(q, vec3(float(n)))))) return;
  const ivec3 f = min(ivec3(q), ivec3(n - 1));
  const uint e = cb_slot(base, slots, uvec3(f >> int(CB_BRICK_LOG2)));
  // An empty slot: zero unless the fine stencil reaches a neighbouring slot (sampleBricks()).
  if (e == CB_EMPTY_SLOT) {
    const ivec3 slot_lo = (f >> int(CB_BRICK_LOG2)) * int(CB_BRICK_EDGE);
    const vec3 lo = floor(v);
    if (all(greaterThanEqual(lo, vec3(slot_lo))) && all(lessThanEqual(lo + 1.0, vec3(slot_lo + int(CB_BRICK_EDGE) - 1)))) return;
  }
  const int l = e == CB_EMPTY_SLOT ? 0 : int(e >> CB_SLOT_BRICK_BITS), s = 1 << l, nl = n >> l;
  const vec3 u = q / float(s) - 0.5;
  const vec3 u0 = floor(u);
  const vec3 t = u - u0;
  for (int k = 0; k < 8; ++k) {
    const ivec3 d = ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    const ivec3 c = clamp(ivec3(u0) + d, ivec3(0), ivec3(nl - 1));
    vec3 crgb;
    uvec2 cdir;
    if (!cb_brickCell(base, slots, encoding, c * s + (s >> 1), crgb, cdir)) continue;
    const vec3 wv = mix(vec3(1.0) - t, t, vec3(d));
    const float w = wv.x * wv.y * wv.z;
    rgb += w * crgb;
    dir += (w * (crgb.x + crgb.y + crgb.z) * (1.0 / 3.0)) * cb_octahedral(cdir);
  }
}

void cb_sample(uint slots, uint encoding, vec3 v, out vec3 rgb, out vec3 dir) { cb_sample_at(0u, slots, encoding, v, rgb, dir); }
