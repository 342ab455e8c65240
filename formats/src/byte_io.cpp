#include "caustica/format/byte_io.h"

#include <cstring>

namespace caustica::format {
void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
void putU64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
void putF32(std::vector<std::uint8_t>& out, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  putU32(out, v);
}
void storeU32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
void storeU16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = std::uint8_t(v & 0xFFu);
  p[1] = std::uint8_t(v >> 8);
}
void storeF32(std::uint8_t* p, float f) noexcept {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  storeU32(p, v);
}

namespace {

void putF32x3(std::vector<std::uint8_t>& out, const std::array<float, 3>& a) {
  for (float f : a) putF32(out, f);
}
std::array<float, 3> loadF32x3(const std::uint8_t* p) noexcept {
  return {loadF32(p), loadF32(p + 4), loadF32(p + 8)};
}

}  // namespace


// Byte offsets: formats/SPEC.md, section HEAD.
void encodeHeader(const AssetHeader& h, std::vector<std::uint8_t>& out) {
  putF32x3(out, h.centre);
  putF32(out, h.bounding_radius);
  putF32(out, h.metres_per_unit);
  putU32(out, std::uint32_t(h.material));
  putF32x3(out, h.ior);
  putF32x3(out, h.absorption);
  putF32x3(out, h.reflectance);
  putU32(out, h.geodesic_level);
  putU32(out, std::uint32_t(h.volume_type));
  putU32(out, std::uint32_t(h.encoding));
  putF32(out, h.volume_radius);
  putU32(out, h.grid_resolution);
  putU32(out, h.shell_count);
  putU32(out, h.shell_level);
  putU64(out, h.photons_per_sample);
  putU64(out, h.seed);
  putU32(out, h.max_bounces);
  putU32(out, h.fresnel);
  putU32(out, std::uint32_t(h.symmetry));
  putU32(out, h.lod_levels);
  putU64(out, h.scene_hash);  // kHeaderBytesV4 up to here
  putU32(out, h.channels);    // v5
  putF32x3(out, h.light_extinction);  // kHeaderBytes in all (AssetFormat.HeaderIs144Bytes)
}

AssetHeader decodeHeader(const std::uint8_t* p, bool v5) noexcept {
  AssetHeader h;
  h.centre = loadF32x3(p + 0);
  h.bounding_radius = loadF32(p + 12);
  h.metres_per_unit = loadF32(p + 16);
  h.material = MaterialType(loadU32(p + 20));
  h.ior = loadF32x3(p + 24);
  h.absorption = loadF32x3(p + 36);
  h.reflectance = loadF32x3(p + 48);
  h.geodesic_level = loadU32(p + 60);
  h.volume_type = VolumeType(loadU32(p + 64));
  h.encoding = Encoding(loadU32(p + 68));
  h.volume_radius = loadF32(p + 72);
  h.grid_resolution = loadU32(p + 76);
  h.shell_count = loadU32(p + 80);
  h.shell_level = loadU32(p + 84);
  h.photons_per_sample = loadU64(p + 88);
  h.seed = loadU64(p + 96);
  h.max_bounces = loadU32(p + 104);
  h.fresnel = loadU32(p + 108);
  h.symmetry = Symmetry(loadU32(p + 112));
  h.lod_levels = loadU32(p + 116);
  h.scene_hash = loadU64(p + 120);
  if (v5) {
    h.channels = loadU32(p + 128);
    h.light_extinction = loadF32x3(p + 132);
  }
  return h;
}

void encodeLightSample(const LightSample& s, std::vector<std::uint8_t>& out) {
  putU32(out, s.geodesic_index);
  putF32x3(out, s.direction);
}

LightSample decodeLightSample(const std::uint8_t* p) noexcept {
  return LightSample{loadU32(p), loadF32x3(p + 4)};
}

void encodeTocEntry(const TocEntry& e, std::vector<std::uint8_t>& out) {
  putU32(out, e.tag);
  putU32(out, e.index);
  putU64(out, e.offset);
  putU64(out, e.size);
  putU32(out, e.crc);
  putU32(out, 0);  // reserved
}

// Byte offsets: formats/SPEC.md, section MESH.
void encodeMeshRecord(const MeshRecord& m, std::vector<std::uint8_t>& out) {
  for (std::uint64_t v : {m.file_vertices, m.file_faces, m.vertices, m.triangles, m.dropped_faces, m.degenerate_triangles,
                          m.boundary_edges, m.non_manifold_edges, m.inconsistent_edges, m.flipped_triangles, m.components})
    putU64(out, v);
  putU32(out, m.normals);
  putF32(out, m.crease_deg);
  putU32(out, m.file_normals);
  putU32(out, m.importer_warnings);  // kMeshRecordBytes in all
}

MeshRecord decodeMeshRecord(const std::uint8_t* p) noexcept {
  MeshRecord m;
  std::uint64_t* fields[11] = {&m.file_vertices, &m.file_faces, &m.vertices, &m.triangles, &m.dropped_faces,
                               &m.degenerate_triangles, &m.boundary_edges, &m.non_manifold_edges,
                               &m.inconsistent_edges, &m.flipped_triangles, &m.components};
  for (int i = 0; i < 11; ++i) *fields[i] = loadU64(p + 8 * i);
  m.normals = loadU32(p + 88);
  m.crease_deg = loadF32(p + 92);
  m.file_normals = loadU32(p + 96);
  m.importer_warnings = loadU32(p + 100);
  return m;
}

TocEntry decodeTocEntry(const std::uint8_t* p) noexcept {
  return TocEntry{loadU32(p), loadU32(p + 4), loadU64(p + 8), loadU64(p + 16), loadU32(p + 24)};
}

void encodePreamble(std::uint64_t toc_offset, std::uint32_t toc_count, std::uint32_t toc_crc,
                    std::vector<std::uint8_t>& out) {
  out.insert(out.end(), kMagic, kMagic + 8);
  putU32(out, kFormatVersion);
  putU32(out, 0);  // flags
  putU64(out, toc_offset);
  putU32(out, toc_count);
  putU32(out, toc_crc);
}

}  // namespace caustica::format
