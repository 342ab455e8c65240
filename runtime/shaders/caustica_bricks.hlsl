// Caustica: sampling the cooked sparse layout of a `vdb` volume on the GPU, in HLSL: line for line
// caustica_bricks.glsl (SPEC.md "Sparse payload"; runtime/src/brick_volume.cpp on the CPU).
//
// Before including this file, define the function that reads the payloads' 32-bit words:
//   uint cb_word(uint index);   // little-endian word `index` of the buffer holding the payloads
// then call cb_sample_at(base, slots_per_axis, encoding, v, rgb, dir): `base` the word offset of
// the light sample's payload in that buffer, v in fine-cell units, cell centres on integers.

static const uint CB_BRICK_LOG2 = 3u;
static const uint CB_BRICK_EDGE = 8u;
static const uint CB_BRICK_CELLS = 512u;
static const uint CB_EMPTY_SLOT = 0xFFFFFFFFu;
static const uint CB_SLOT_BRICK_BITS = 28u;
static const uint CB_SLOT_BRICK_MASK = 0x0FFFFFFFu;
static const uint CB_HEADER_BYTES = 16u;
static const uint CB_HALF_RGB_OCT16 = 2u;
static const uint CB_RGB9E5_OCT16 = 3u;

uint cb_cellBytes(uint encoding) { return encoding == CB_HALF_RGB_OCT16 ? 10u : encoding == CB_RGB9E5_OCT16 ? 8u : 16u; }

uint cb_dataOffset(uint slots) { return (CB_HEADER_BYTES + 4u * slots * slots * slots + 15u) / 16u * 16u; }

uint cb_u16(uint base, uint byte_offset) {
  const uint w = cb_word(base + (byte_offset >> 2));
  return (byte_offset & 2u) != 0u ? (w >> 16) : (w & 0xFFFFu);
}

uint cb_slot(uint base, uint slots, uint3 b) { return cb_word(base + (CB_HEADER_BYTES >> 2) + (b.z * slots + b.y) * slots + b.x); }

void cb_cell(uint base, uint encoding, uint data_offset, uint cell, out float3 rgb, out uint2 dir) {
  const uint at = data_offset + cell * cb_cellBytes(encoding);
  if (encoding == CB_HALF_RGB_OCT16) {
    rgb = float3(f16tof32(cb_u16(base, at)), f16tof32(cb_u16(base, at + 2u)), f16tof32(cb_u16(base, at + 4u)));
    dir = uint2(cb_u16(base, at + 6u), cb_u16(base, at + 8u));
  } else if (encoding == CB_RGB9E5_OCT16) {
    const uint v = cb_word(base + (at >> 2));
    const float scale = exp2(float(int(v >> 27)) - 24.0);
    rgb = float3(float(v & 0x1FFu), float((v >> 9) & 0x1FFu), float((v >> 18) & 0x1FFu)) * scale;
    const uint d = cb_word(base + (at >> 2) + 1u);
    dir = uint2(d & 0xFFFFu, d >> 16);
  } else {
    rgb = float3(asfloat(cb_word(base + (at >> 2))), asfloat(cb_word(base + (at >> 2) + 1u)), asfloat(cb_word(base + (at >> 2) + 2u)));
    const uint d = cb_word(base + (at >> 2) + 3u);
    dir = uint2(d & 0xFFFFu, d >> 16);
  }
}

float3 cb_octahedral(uint2 e) {
  const float x = float(e.x) * (2.0 / 65535.0) - 1.0;
  const float y = float(e.y) * (2.0 / 65535.0) - 1.0;
  const float z = 1.0 - abs(x) - abs(y);
  const float t = max(-z, 0.0);
  return float3(x >= 0.0 ? x - t : x + t, y >= 0.0 ? y - t : y + t, z);
}

bool cb_brickCell(uint base, uint slots, uint encoding, int3 f, out float3 rgb, out uint2 dir) {
  rgb = float3(0.0, 0.0, 0.0);
  dir = uint2(0u, 0u);
  const int3 b = f >> int(CB_BRICK_LOG2);
  const uint e = cb_slot(base, slots, uint3(b));
  if (e == CB_EMPTY_SLOT) return false;
  const int l = int(e >> CB_SLOT_BRICK_BITS);
  const int3 local = (f >> l) - ((b >> l) << int(CB_BRICK_LOG2));
  const uint cell = (e & CB_SLOT_BRICK_MASK) * CB_BRICK_CELLS + uint((local.z * int(CB_BRICK_EDGE) + local.y) * int(CB_BRICK_EDGE) + local.x);
  cb_cell(base, encoding, cb_dataOffset(slots), cell, rgb, dir);
  return true;
}

void cb_sample_at(uint base, uint slots, uint encoding, float3 v, out float3 rgb, out float3 dir) {
  rgb = float3(0.0, 0.0, 0.0);
  dir = float3(0.0, 0.0, 0.0);
  const int n = int(slots * CB_BRICK_EDGE);
  const float3 q = v + 0.5;
  if (!(all(q >= 0.0) && all(q <= float(n)))) return;
  const int3 f = min(int3(q), int3(n - 1, n - 1, n - 1));
  const uint e = cb_slot(base, slots, uint3(f >> int(CB_BRICK_LOG2)));
  if (e == CB_EMPTY_SLOT) {
    const int3 slot_lo = (f >> int(CB_BRICK_LOG2)) * int(CB_BRICK_EDGE);
    const float3 lo = floor(v);
    if (all(lo >= float3(slot_lo)) && all(lo + 1.0 <= float3(slot_lo + int(CB_BRICK_EDGE) - 1))) return;
  }
  const int l = e == CB_EMPTY_SLOT ? 0 : int(e >> CB_SLOT_BRICK_BITS), s = 1 << l, nl = n >> l;
  const float3 u = q / float(s) - 0.5;
  const float3 u0 = floor(u);
  const float3 t = u - u0;
  for (int k = 0; k < 8; ++k) {
    const int3 d = int3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    const int3 c = clamp(int3(u0) + d, int3(0, 0, 0), int3(nl - 1, nl - 1, nl - 1));
    float3 crgb;
    uint2 cdir;
    if (!cb_brickCell(base, slots, encoding, c * s + (s >> 1), crgb, cdir)) continue;
    const float3 wv = lerp(float3(1.0, 1.0, 1.0) - t, t, float3(d));
    const float w = wv.x * wv.y * wv.z;
    rgb += w * crgb;
    dir += (w * (crgb.x + crgb.y + crgb.z) * (1.0 / 3.0)) * cb_octahedral(cdir);
  }
}
