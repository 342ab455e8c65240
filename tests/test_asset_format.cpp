// Asset format v2 (v1 still read): round trip, the mesh record, 64-bit offsets and memory maps,
// and rejection of truncated, corrupted and foreign files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

#include "caustica/format/asset_reader.h"
#include "caustica/format/asset_writer.h"
#include "caustica/format/byte_io.h"
#include "caustica/format/crc32.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/format/file_io.h"
#include "caustica/format/wavefront_layout.h"
#include "support/bake_fixture.h"

// Heap allocations made by this thread while counting (a replaced global operator new): what a
// noexcept encoder must not do, since a std::bad_alloc inside it would terminate the program.
namespace {
thread_local bool g_counting = false;
thread_local int g_allocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
// (GCC sees the free() of a new'd pointer once these are inlined: the pair is this file's own.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace caustica::format {
namespace {

AssetHeader smallShellHeader() {
  AssetHeader h;
  h.centre = {0.5f, -1.0f, 2.0f};
  h.bounding_radius = 1.25f;
  h.material = MaterialType::Metal;
  h.reflectance = {0.9f, 0.8f, 0.7f};
  h.geodesic_level = 1;
  h.volume_type = VolumeType::Shells;
  h.volume_radius = 3.75f;
  h.shell_count = 3;
  h.shell_level = 1;
  h.photons_per_sample = 12345;
  h.seed = 99;
  h.max_bounces = 5;
  h.fresnel = 1;
  h.scene_hash = 0x0123456789ABCDEFull;
  return h;
}

std::vector<std::uint8_t> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Writes a 2-sample shell asset with recognisable payloads and returns its bytes.
std::vector<std::uint8_t> writeSmallAsset(const std::string& path) {
  const AssetHeader h = smallShellHeader();
  std::vector<LightSample> lights = {{0, {0, 0, 1}}, {5, {1, 0, 0}}};
  AssetWriter w;
  EXPECT_TRUE(w.open(path, h, lights, {1.25f, 2.0f, 3.75f}).ok());
  const std::uint64_t n = cellsPerSample(h);
  for (std::uint32_t s : {1u, 0u}) {  // any order
    std::vector<Cell> cells(n);
    for (std::uint64_t i = 0; i < n; ++i) cells[i] = Cell{{float(i), float(s), 0.5f}, {std::uint16_t(i), 7}};
    EXPECT_TRUE(w.writeSample(s, cells.data(), n).ok());
  }
  EXPECT_TRUE(w.finish().ok());
  return readAll(path);
}

// A writer in memory (what an adaptive bake compares its candidates on) gives the very bytes the
// file writer does, and leaves no file behind.
TEST(AssetWriter, InMemoryGivesTheFilesBytes) {
  const std::string path = testing::tempPath("in_memory.caustic");
  const std::vector<std::uint8_t> file = writeSmallAsset(path);
  std::remove(path.c_str());
  const AssetHeader h = smallShellHeader();
  AssetMetadata meta;
  meta.header = h;
  meta.lights = {{0, {0, 0, 1}}, {5, {1, 0, 0}}};
  meta.shell_radii = {1.25f, 2.0f, 3.75f};
  AssetWriter w;
  ASSERT_TRUE(w.openInMemory(meta).ok());
  const std::uint64_t n = cellsPerSample(h);
  for (std::uint32_t s : {1u, 0u}) {
    std::vector<Cell> cells(n);
    for (std::uint64_t i = 0; i < n; ++i) cells[i] = Cell{{float(i), float(s), 0.5f}, {std::uint16_t(i), 7}};
    ASSERT_TRUE(w.writeSample(s, cells.data(), n).ok());
  }
  ASSERT_TRUE(w.finish().ok());
  const std::vector<std::uint8_t> memory = w.takeBytes();
  EXPECT_EQ(memory, file);
  EXPECT_EQ(w.bytesWritten(), file.size());
  EXPECT_FALSE(w.writeSample(0, nullptr, 0).ok());  // finished: closed
}

TEST(AssetFormat, HeaderIs144Bytes) {
  std::vector<std::uint8_t> bytes;
  encodeHeader(smallShellHeader(), bytes);
  EXPECT_EQ(bytes.size(), kHeaderBytes);
  EXPECT_EQ(kHeaderBytes, 144u);
}

// The same asset as format `version` (1 to 4) writes it: every section copied in order, the
// header cut to its 128 bytes of v1-v4, the table of contents and the preamble rebuilt.
std::vector<std::uint8_t> asOldVersion(const std::vector<std::uint8_t>& v5, std::uint32_t version) {
  const std::uint64_t toc_offset = loadU64(&v5[16]);
  const std::uint32_t count = loadU32(&v5[24]);
  std::vector<std::uint8_t> out(kPreambleBytes, 0), toc;
  for (std::uint32_t i = 0; i < count; ++i) {
    TocEntry e = decodeTocEntry(&v5[toc_offset + kTocEntryBytes * i]);
    const std::uint64_t size = e.tag == kTagHeader ? kHeaderBytesV4 : e.size;
    out.resize((out.size() + 15) / 16 * 16, 0);
    const std::uint64_t offset = out.size();
    out.insert(out.end(), v5.begin() + std::ptrdiff_t(e.offset), v5.begin() + std::ptrdiff_t(e.offset + size));
    e.offset = offset, e.size = size, e.crc = crc32(&out[offset], size);
    encodeTocEntry(e, toc);
  }
  const std::uint64_t new_toc = out.size();
  out.insert(out.end(), toc.begin(), toc.end());
  std::vector<std::uint8_t> preamble;
  encodePreamble(new_toc, count, crc32(toc.data(), toc.size()), preamble);
  std::copy(preamble.begin(), preamble.end(), out.begin());
  out[8] = std::uint8_t(version);
  return out;
}

TEST(AssetFormat, RoundTrip) {
  const std::string path = testing::tempPath("roundtrip.caustic");
  const auto bytes = writeSmallAsset(path);
  std::remove(path.c_str());
  AssetFile file;
  const Status s = AssetFile::fromBytes(bytes, file);
  ASSERT_TRUE(s.ok()) << s.message;
  const AssetView& v = file.view();
  const AssetHeader& h = v.header();
  const AssetHeader e = smallShellHeader();
  EXPECT_EQ(h.centre, e.centre);
  EXPECT_EQ(h.bounding_radius, e.bounding_radius);
  EXPECT_EQ(h.material, e.material);
  EXPECT_EQ(h.reflectance, e.reflectance);
  EXPECT_EQ(h.volume_type, e.volume_type);
  EXPECT_EQ(h.shell_count, 3u);
  EXPECT_EQ(h.photons_per_sample, e.photons_per_sample);
  EXPECT_EQ(h.seed, e.seed);
  EXPECT_EQ(h.scene_hash, e.scene_hash);
  ASSERT_EQ(v.sampleCount(), 2u);
  EXPECT_EQ(v.lights()[1].geodesic_index, 5u);
  EXPECT_EQ(v.shellRadii(), (std::vector<float>{1.25f, 2.0f, 3.75f}));
  EXPECT_EQ(v.cellsPerSample(), 3u * 42u);
  for (std::size_t s2 = 0; s2 < 2; ++s2) {
    EXPECT_EQ(v.payload(s2)[17].rgb[0], 17.0f);
    EXPECT_EQ(v.payload(s2)[17].rgb[1], float(s2));
    EXPECT_EQ(v.payload(s2)[17].dir[1], 7);
  }
}

TEST(AssetFormat, RejectsEveryTruncation) {
  const std::string path = testing::tempPath("trunc.caustic");
  const auto bytes = writeSmallAsset(path);
  std::remove(path.c_str());
  // Every prefix is rejected (the TOC is at the end), with no crash and no read past the end
  // (run under AddressSanitizer with ./run.sh test --sanitize).
  for (std::size_t len = 0; len < bytes.size(); len += (len < 256 ? 1 : 97)) {
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(len));
    AssetFile f;
    const Status s = AssetFile::fromBytes(cut, f);
    EXPECT_FALSE(s.ok()) << "length " << len;
    EXPECT_FALSE(s.message.empty());
  }
}

TEST(AssetFormat, RejectsCorruptionAnywhere) {
  const std::string path = testing::tempPath("corrupt.caustic");
  const auto bytes = writeSmallAsset(path);
  std::remove(path.c_str());
  // Flip one bit at many offsets, skipping padding between sections (which no checksum covers).
  std::size_t rejected = 0, tried = 0;
  for (std::size_t at = 0; at < bytes.size(); at += 13) {
    std::vector<std::uint8_t> bad = bytes;
    bad[at] ^= 0x10;
    AssetFile f;
    ++tried;
    rejected += !AssetFile::fromBytes(bad, f).ok();
  }
  // Only padding bytes (< 16 per section) can change unnoticed.
  EXPECT_GE(double(rejected) / double(tried), 0.97) << rejected << " of " << tried;
  // A flip inside a payload is a checksum error.
  std::vector<std::uint8_t> bad = bytes;
  bad[bytes.size() / 2] ^= 1;
  AssetFile f;
  const Status s = AssetFile::fromBytes(bad, f);
  EXPECT_EQ(s.code, ErrorCode::Corrupted);
}

TEST(AssetFormat, RejectsForeignFilesAndOtherVersions) {
  AssetFile f;
  const std::string png = "\x89PNG\r\n\x1a\n and then some more bytes to look like a file";
  EXPECT_EQ(AssetFile::fromBytes(std::vector<std::uint8_t>(png.begin(), png.end()), f).code, ErrorCode::NotAnAsset);
  EXPECT_EQ(AssetFile::fromBytes({}, f).code, ErrorCode::NotAnAsset);
  const std::string path = testing::tempPath("version.caustic");
  auto bytes = writeSmallAsset(path);
  std::remove(path.c_str());
  bytes[8] = std::uint8_t(format::kFormatVersion + 1);  // a format version from the future
  EXPECT_EQ(AssetFile::fromBytes(bytes, f).code, ErrorCode::UnsupportedVersion);
  bytes[8] = 0;
  EXPECT_EQ(AssetFile::fromBytes(bytes, f).code, ErrorCode::UnsupportedVersion);
  // A v5 file labelled v4 has a header of the wrong size.
  bytes[8] = 4;
  EXPECT_EQ(AssetFile::fromBytes(bytes, f).code, ErrorCode::Corrupted);
  bytes[8] = std::uint8_t(format::kFormatVersion);
  // Versions 1 (before the MESH section) to 4 (the 128-byte header) still read: this asset has no
  // section of a later version.
  for (std::uint32_t v : {4u, 3u, 2u}) {
    const Status s = AssetFile::fromBytes(asOldVersion(bytes, v), f);
    EXPECT_TRUE(s.ok()) << v << ": " << s.message;
    EXPECT_EQ(f.view().version(), v);
    EXPECT_EQ(f.view().header().channels, 0u);
  }
  const Status v1 = AssetFile::fromBytes(asOldVersion(bytes, 1), f);
  EXPECT_TRUE(v1.ok()) << v1.message;
  EXPECT_EQ(f.view().version(), 1u);
  EXPECT_EQ(f.view().mesh(), nullptr);
  EXPECT_EQ(AssetFile::open("/nonexistent/dir/x.caustic", f).code, ErrorCode::IoError);
}

TEST(AssetWriter, NothingUnderTheFinalNameUntilFinished) {
  const std::string path = testing::tempPath("atomic.caustic");
  std::remove(path.c_str());
  {
    AssetWriter w;
    ASSERT_TRUE(w.open(path, smallShellHeader(), {{0, {0, 0, 1}}}, {1.25f, 2.0f, 3.75f}).ok());
    std::ifstream probe(path);
    EXPECT_FALSE(probe.good()) << "final name exists before finish()";
    EXPECT_FALSE(w.finish().ok()) << "finish() must refuse a missing payload";
  }  // abandoned: the temporary file is removed
  std::ifstream partial(path + ".partial");
  EXPECT_FALSE(partial.good());
  std::ifstream final_file(path);
  EXPECT_FALSE(final_file.good());
}

TEST(AssetWriter, RefusesNonFiniteValues) {
  const std::string path = testing::tempPath("nan.caustic");
  AssetWriter w;
  const AssetHeader h = smallShellHeader();
  ASSERT_TRUE(w.open(path, h, {{0, {0, 0, 1}}}, {1.25f, 2.0f, 3.75f}).ok());
  std::vector<Cell> cells(cellsPerSample(h), Cell{{0, 0, 0}, {0, 0}});
  cells[3].rgb[1] = NAN;
  EXPECT_FALSE(w.writeSample(0, cells.data(), cells.size()).ok());
  cells[3].rgb[1] = INFINITY;
  EXPECT_FALSE(w.writeSample(0, cells.data(), cells.size()).ok());
  // Already encoded bytes (the baker's path) are checked alike.
  std::vector<std::uint8_t> encoded;
  encodeCells(h.encoding, cells.data(), cells.size(), encoded);
  EXPECT_FALSE(w.writeEncodedSample(0, encoded.data(), encoded.size()).ok());
  cells[3].rgb[1] = 1.0f;
  encodeCells(h.encoding, cells.data(), cells.size(), encoded);
  EXPECT_TRUE(w.writeEncodedSample(0, encoded.data(), encoded.size()).ok());
}

TEST(AssetFormat, TheMeshRecordRoundTrips) {
  const std::string path = testing::tempPath("mesh_record.caustic");
  AssetMetadata m;
  m.header = smallShellHeader();
  m.lights = {{0, {0, 0, 1}}};
  m.shell_radii = {1.25f, 2.0f, 3.75f};
  m.has_mesh = true;
  m.mesh.file_vertices = 11184, m.mesh.vertices = 2099, m.mesh.triangles = 3732, m.mesh.boundary_edges = 393;
  m.mesh.non_manifold_edges = 14, m.mesh.components = 51, m.mesh.normals = 2, m.mesh.crease_deg = 30.0f;
  m.mesh.file_normals = 1, m.mesh.importer_warnings = 3, m.mesh.flipped_triangles = 1ull << 40;
  AssetWriter w;
  ASSERT_TRUE(w.open(path, m).ok());
  std::vector<Cell> cells(cellsPerSample(m.header), Cell{{1, 2, 3}, {0, 0}});
  ASSERT_TRUE(w.writeSample(0, cells.data(), cells.size()).ok());
  ASSERT_TRUE(w.finish().ok());
  AssetFile f;
  ASSERT_TRUE(AssetFile::open(path, f).ok());
  std::remove(path.c_str());
  ASSERT_NE(f.view().mesh(), nullptr);
  const MeshRecord& r = *f.view().mesh();
  EXPECT_EQ(f.view().version(), kFormatVersion);
  EXPECT_EQ(r.file_vertices, 11184u);
  EXPECT_EQ(r.boundary_edges, 393u);
  EXPECT_EQ(r.components, 51u);
  EXPECT_EQ(r.flipped_triangles, 1ull << 40);
  EXPECT_EQ(r.normals, 2u);
  EXPECT_EQ(r.crease_deg, 30.0f);
  EXPECT_EQ(r.file_normals, 1u);
  EXPECT_EQ(r.importer_warnings, 3u);
}

// Offsets past 2 GiB (a `long` on Windows): a sparse file of 3 GiB and a byte at its end, through
// the writer's seek/tell and the reader's memory map. Sparse: no disk space is used.
TEST(FileIo, OffsetsAndMapsBeyondTwoGibibytes) {
  const std::string path = testing::tempPath("large.bin");
  const std::uint64_t at = 3ull << 30;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_TRUE(seekTo(f, at));
  ASSERT_EQ(std::fputc(0x5A, f), 0x5A);
  std::uint64_t end = 0;
  ASSERT_TRUE(tellOffset(f, end));
  EXPECT_EQ(end, at + 1);
  ASSERT_TRUE(seekTo(f, at - 7));
  ASSERT_EQ(std::fputc(0x21, f), 0x21);
  std::fclose(f);
  MappedFile m;
  ASSERT_TRUE(m.open(path).ok());
  EXPECT_EQ(m.size(), at + 1);
  EXPECT_TRUE(m.isMapped());
  EXPECT_EQ(m.data()[at], 0x5A);
  EXPECT_EQ(m.data()[at - 7], 0x21);
  EXPECT_EQ(m.data()[at / 2], 0);
  ASSERT_TRUE(truncateFile(path, 16));
  ASSERT_TRUE(m.open(path).ok());
  EXPECT_EQ(m.size(), 16u);
  std::remove(path.c_str());
  EXPECT_EQ(m.open(path).code, ErrorCode::IoError);  // gone
}

}  // namespace
}  // namespace caustica::format

namespace caustica::format {
namespace {

// Every one of the 65536 halves decodes to its IEEE value: sign, (1 + m / 1024) 2^(e - 15) for
// normal ones, m 2^-24 for subnormal ones, infinities and NaNs as such.
TEST(CellEncoding, EveryHalfDecodesExactly) {
  for (std::uint32_t h = 0; h < 65536; ++h) {
    const std::uint32_t e = (h >> 10) & 0x1Fu, m = h & 0x3FFu;
    const double sign = (h & 0x8000u) != 0 ? -1.0 : 1.0;
    const float f = halfToFloat(std::uint16_t(h));
    if (e == 31) {
      EXPECT_TRUE(m == 0 ? std::isinf(f) && std::signbit(f) == (sign < 0) : std::isnan(f)) << h;
      continue;
    }
    const double want = sign * (e == 0 ? std::ldexp(double(m), -24) : std::ldexp(1.0 + double(m) / 1024.0, int(e) - 15));
    ASSERT_EQ(double(f), want) << h;
    ASSERT_EQ(std::signbit(f), sign < 0) << h;  // -0 too
  }
}

TEST(CellEncoding, HalfAndSharedExponentRoundTrip) {
  // Exactly representable halves come back exactly; others within half an ulp (2^-11 relative).
  for (float v : {0.0f, 1.0f, 0.5f, 2.0f, 1024.0f, 65504.0f, 6.1035156e-05f, 5.9604645e-08f}) EXPECT_EQ(halfToFloat(floatToHalf(v)), v);
  for (float v = 1e-6f; v < 6e4f; v *= 1.37f)
    EXPECT_NEAR(halfToFloat(floatToHalf(v)), v, std::max(v * 4.9e-4f, 3e-8f)) << v;
  EXPECT_EQ(halfToFloat(floatToHalf(1e9f)), 65504.0f);  // clamped to the largest finite half
  // Shared exponent: each channel within half a step of the largest channel's 9-bit mantissa.
  for (float r : {0.0f, 0.3f, 7.0f, 1500.0f})
    for (float g : {0.01f, 2.0f, 900.0f}) {
      float out[3];
      unpackRgb9e5(packRgb9e5(r, g, 0.5f), out);
      const float step = std::ldexp(1.0f, int(std::floor(std::log2(std::max({r, g, 0.5f})))) + 1 - 9);
      EXPECT_NEAR(out[0], r, 0.5f * step + 1e-7f);
      EXPECT_NEAR(out[1], g, 0.5f * step + 1e-7f);
      EXPECT_NEAR(out[2], 0.5f, 0.5f * step + 1e-7f);
    }
}

// packRgb9e5 takes its exponent from the float's bits and divides by multiplying with the exact
// reciprocal (the sheet builder packs every ray's transmittance on a compact sample's first use);
// the codes must be those of the logarithm formula the format was written with (SPEC.md), which
// differ from the bits only just under a power of two, where the mantissa check raises both alike.
TEST(CellEncoding, SharedExponentCodesEqualTheLogarithmFormula) {
  auto reference = [](float r, float g, float b) {
    constexpr int kN = 9, kB = 15;
    constexpr float kMax = float((1 << kN) - 1) / float(1 << kN) * 65536.0f;
    auto clampc = [](float v) { return v > 0.0f ? (v < kMax ? v : kMax) : 0.0f; };
    r = clampc(r), g = clampc(g), b = clampc(b);
    const float m = std::fmax(r, std::fmax(g, b));
    int e = std::max(-kB - 1, int(std::floor(std::log2(std::fmax(m, 1e-30f))))) + 1 + kB;
    float denom = std::ldexp(1.0f, e - kB - kN);
    if (int(std::floor(m / denom + 0.5f)) == (1 << kN)) denom *= 2.0f, ++e;
    const auto q = [&](float v) { return std::uint32_t(std::floor(v / denom + 0.5f)); };
    return q(r) | (q(g) << 9) | (q(b) << 18) | (std::uint32_t(e) << 27);
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  int checked = 0;
  for (int k = -40; k <= 17; ++k)
    for (int ulps = -300; ulps <= 300; ++ulps) {
      // Around 2^k, a few ulps and then ever wider, and random other channels below it.
      const float p = std::ldexp(1.0f, k);
      const float m = ulps == 0 ? p : std::nextafter(p, ulps < 0 ? 0.0f : 1e30f) * (1.0f + float(ulps) * float(std::abs(ulps)) * 1e-9f);
      const float g = m * u(rng), b = m * u(rng) * u(rng);
      ASSERT_EQ(packRgb9e5(m, g, b), reference(m, g, b)) << m;
      ASSERT_EQ(packRgb9e5(g, b, m), reference(g, b, m)) << m;
      ++checked;
    }
  for (float v : {0.0f, -1.0f, 1e-38f, 1e-30f, 65408.0f, 1e9f, std::numeric_limits<float>::infinity()})
    EXPECT_EQ(packRgb9e5(v, 0.5f * v, 0.0f), reference(v, 0.5f * v, 0.0f)) << v;
  EXPECT_GT(checked, 30000);
}

TEST(CellEncoding, EveryEncodingRoundTripsThroughTheAsset) {
  for (Encoding e : {Encoding::Float32RgbOct16, Encoding::HalfRgbOct16, Encoding::Rgb9e5Oct16}) {
    AssetHeader h = smallShellHeader();
    h.encoding = e;
    const std::string path = testing::tempPath("enc.caustic");
    AssetWriter w;
    ASSERT_TRUE(w.open(path, h, {{0, {0, 0, 1}}}, {1.25f, 2.0f, 3.75f}).ok());
    std::vector<Cell> cells(cellsPerSample(h));
    for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = Cell{{0.1f * float(i), 2.0f, 0.25f}, {std::uint16_t(i), 9}};
    ASSERT_TRUE(w.writeSample(0, cells.data(), cells.size()).ok());
    ASSERT_TRUE(w.finish().ok());
    AssetFile f;
    const Status s = AssetFile::open(path, f);
    std::remove(path.c_str());
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_EQ(f.view().cellsPerSample(), cells.size());
    for (std::size_t i = 0; i < cells.size(); i += 7) {
      const Cell c = f.view().cell(0, i);
      const float tol = e == Encoding::Float32RgbOct16 ? 0.0f : e == Encoding::HalfRgbOct16 ? 5e-4f * 13.0f : 13.0f / 512.0f;
      EXPECT_NEAR(c.rgb[0], cells[i].rgb[0], tol);
      EXPECT_EQ(c.dir[0], cells[i].dir[0]);
      EXPECT_EQ(c.dir[1], 9);
    }
  }
}

// Resuming a partial file: a partial cut anywhere continues to the same bytes as one write; a
// partial cut inside its metadata starts afresh; one of another header is refused.
TEST(AssetWriter, ResumesAPartialFileCutAnywhere) {
  const AssetHeader h = smallShellHeader();
  const std::vector<LightSample> lights = {{0, {0, 0, 1}}, {5, {1, 0, 0}}, {7, {0, 1, 0}}};
  const std::uint64_t n = cellsPerSample(h);
  auto cellsOf = [&](std::uint32_t s) {
    std::vector<Cell> cells(n);
    for (std::uint64_t i = 0; i < n; ++i) cells[i] = Cell{{float(i), float(s), 0.25f}, {std::uint16_t(i), 3}};
    return cells;
  };
  const std::string path = testing::tempPath("resume.caustic");
  // The whole file, and the partial file and journal it leaves after each payload.
  std::vector<std::vector<std::uint8_t>> partials, journals;
  {
    AssetWriter w;
    w.keepPartial(true);
    ASSERT_TRUE(w.open(path, h, lights, {1.25f, 2.0f, 3.75f}).ok());
    for (std::uint32_t s = 0; s < 3; ++s) {
      partials.push_back(readAll(path + ".partial"));
      journals.push_back(readAll(path + ".partial.journal"));
      ASSERT_TRUE(w.writeSample(s, cellsOf(s).data(), n).ok());
    }
    ASSERT_TRUE(w.finish().ok());
  }
  const std::vector<std::uint8_t> whole = readAll(path);
  // Cut points: inside the metadata, at each payload boundary, and inside each payload.
  for (std::size_t k = 0; k < partials.size(); ++k) {
    for (std::size_t cut : {std::size_t(20), partials[k].size(), partials[k].size() + 100}) {
      {
        std::vector<std::uint8_t> bytes(whole.begin(), whole.begin() + std::ptrdiff_t(std::min(cut, whole.size())));
        std::ofstream(path + ".partial", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        // The journal as it was after payload k, plus (for the cut inside a payload) the entry of
        // payload k, which the cut file no longer matches.
        const std::vector<std::uint8_t>& j = k + 1 < journals.size() ? journals[k + 1] : journals[k];
        std::ofstream(path + ".partial.journal", std::ios::binary).write(reinterpret_cast<const char*>(j.data()), std::streamsize(j.size()));
      }
      AssetWriter w;
      ASSERT_TRUE(w.open(path, h, lights, {1.25f, 2.0f, 3.75f}, {}, {}, WriteMode::Resume).ok()) << k << " " << cut;
      for (std::uint32_t s = 0; s < 3; ++s) {
        if (!w.hasSample(s)) {
          ASSERT_TRUE(w.writeSample(s, cellsOf(s).data(), n).ok());
        }
      }
      ASSERT_TRUE(w.finish().ok());
      EXPECT_EQ(readAll(path), whole) << "payload " << k << ", cut at " << cut;
    }
  }
  // Another header: refused, and the partial file is left alone.
  {
    AssetWriter w;
    w.keepPartial(true);
    ASSERT_TRUE(w.open(path, h, lights, {1.25f, 2.0f, 3.75f}).ok());
    ASSERT_TRUE(w.writeSample(0, cellsOf(0).data(), n).ok());
  }
  AssetHeader other = h;
  other.seed = 100;
  AssetWriter w;
  const Status s = w.open(path, other, lights, {1.25f, 2.0f, 3.75f}, {}, {}, WriteMode::Resume);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("different bake"), std::string::npos) << s.message;
  for (const char* ext : {"", ".partial", ".partial.journal"}) std::remove((path + ext).c_str());
}

}  // namespace
}  // namespace caustica::format

namespace caustica::format {
namespace {

// A wavefront payload of a caster with several paths (the prism: rays leave through different
// faces, so blocks split into path leaves and ghosts are stored), as the baker writes it.
SceneDesc prismWavefrontScene() { return caustica::testing::wavefrontMeshScene("prism.obj", 0, 32); }

std::vector<std::uint8_t> prismWavefrontPayload(AssetHeader& header) {
  const AssetFile f = caustica::testing::bakeToAsset(prismWavefrontScene(), BakeOptions{1, 0}, "wave_payload.caustic");
  header = f.view().header();
  return std::vector<std::uint8_t>(f.view().payloadBytes(0), f.view().payloadBytes(0) + f.view().payloadSize(0));
}

// A deferred open (PayloadCheck::Deferred, the runtime's OnFirstUse) checks a wavefront payload's
// layout at once and its records, blocks and tree in verifySample(): a payload broken inside, its
// checksums made to match, opens, and fails when sample 3 is first verified, naming it; an
// up-front open refuses the file.
TEST(WavefrontPayload, DeferredOpenValidatesEachSampleOnFirstUse) {
  const std::string path = caustica::testing::tempPath("wave_deferred.caustic");
  Baker(prismWavefrontScene(), BakeOptions{1, 0}).bakeToFile(path, nullptr);
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  ASSERT_GT(bytes.size(), 1000u);
  AssetView good;
  ASSERT_TRUE(parseAsset(bytes.data(), bytes.size(), good).ok());
  ASSERT_GT(good.sampleCount(), 3u);
  const std::uint64_t payload = std::uint64_t(good.payloadBytes(3) - bytes.data());
  const std::uint64_t nodes = payload + loadU64(&bytes[payload + kWavefrontHeaderBytes + 16 + 8 * 3]);
  // Break the root's link, then make the payload's and the table of contents' checksums match.
  const std::uint32_t bad_link = 7;
  std::memcpy(&bytes[nodes + 40], &bad_link, 4);
  const std::uint64_t toc = loadU64(&bytes[16]);
  const std::uint32_t toc_count = loadU32(&bytes[24]);
  bool fixed = false;
  for (std::uint32_t i = 0; i < toc_count; ++i) {
    std::uint8_t* e = &bytes[toc + std::uint64_t(i) * kTocEntryBytes];
    if (loadU64(e + 8) != payload) continue;
    const std::uint32_t crc = crc32(&bytes[payload], std::size_t(loadU64(e + 16)));
    std::memcpy(e + 24, &crc, 4);
    fixed = true;
  }
  ASSERT_TRUE(fixed);
  const std::uint32_t toc_crc = crc32(&bytes[toc], std::size_t(toc_count) * kTocEntryBytes);
  std::memcpy(&bytes[28], &toc_crc, 4);
  AssetView strict;
  const Status up_front = parseAsset(bytes.data(), bytes.size(), strict, PayloadCheck::UpFront);
  EXPECT_EQ(up_front.code, ErrorCode::Corrupted);
  EXPECT_NE(up_front.message.find("node link"), std::string::npos) << up_front.message;
  AssetView lazy;
  ASSERT_TRUE(parseAsset(bytes.data(), bytes.size(), lazy, PayloadCheck::Deferred).ok());
  const Status first_use = lazy.verifySample(3);
  EXPECT_EQ(first_use.code, ErrorCode::Corrupted);
  EXPECT_NE(first_use.message.find("light sample 3"), std::string::npos) << first_use.message;
  EXPECT_NE(first_use.message.find("node link"), std::string::npos) << first_use.message;
  EXPECT_TRUE(lazy.verifySample(2).ok());
}

// Each field the reader validates, broken alone, is refused ("corrupted"), and no truncation or
// random byte change makes the reader read outside the payload (the sanitizer build checks that).
TEST(WavefrontPayload, ReaderRefusesEachBrokenField) {
  AssetHeader h;
  const std::vector<std::uint8_t> good = prismWavefrontPayload(h);
  WavefrontPayload w;
  ASSERT_TRUE(parseWavefrontPayload(good.data(), good.size(), h, w).ok());
  ASSERT_EQ(w.rays, 32u);
  ASSERT_GT(w.sheet[0].signature_count, 1u);  // several paths
  ASSERT_GT(w.sheet[0].ghost_count, 0u);
  // The first path leaf (path != 0) and the root, for the node cases.
  std::uint32_t path_leaf = 0;
  for (std::uint32_t k = 0; k < w.sheet[0].node_count && path_leaf == 0; ++k)
    if (w.node(0, k).leaf && w.node(0, k).path != 0) path_leaf = k;
  ASSERT_NE(path_leaf, 0u) << "no block of several paths";
  const std::uint64_t sheet = kWavefrontHeaderBytes;
  const std::uint64_t nodes = loadU64(&good[sheet + 16 + 8 * 3]), rays = loadU64(&good[sheet + 16 + 8 * 2]);
  auto refused = [&](const char* what, auto&& edit) {
    std::vector<std::uint8_t> bad = good;
    edit(bad);
    WavefrontPayload out;
    const Status st = parseWavefrontPayload(bad.data(), bad.size(), h, out);
    EXPECT_FALSE(st.ok()) << what;
  };
  auto put32 = [](std::vector<std::uint8_t>& b, std::uint64_t at, std::uint32_t v) { std::memcpy(&b[at], &v, 4); };
  auto putF = [](std::vector<std::uint8_t>& b, std::uint64_t at, float v) { std::memcpy(&b[at], &v, 4); };
  refused("M = 1", [&](auto& b) { put32(b, 0, 1); });
  refused("M too large", [&](auto& b) { put32(b, 0, kMaxWavefrontRays + 1); });
  refused("no sheet", [&](auto& b) { put32(b, 4, 0); });
  refused("unknown flag", [&](auto& b) { put32(b, 8, 1u << 5); });
  refused("position scale 0", [&](auto& b) { putF(b, 12, 0.0f); });
  refused("reserved byte", [&](auto& b) { b[20] = 1; });
  refused("ray count beyond the grid", [&](auto& b) { put32(b, sheet + 4, 32 * 32 + 1); });
  refused("no node", [&](auto& b) { put32(b, sheet + 8, 0); });
  refused("misaligned section", [&](auto& b) { put32(b, sheet + 16 + 8 * 2, std::uint32_t(rays + 8)); });
  refused("section past the end", [&](auto& b) { put32(b, sheet + 16 + 8 * 3, std::uint32_t(b.size())); });
  refused("a ray's signature index", [&](auto& b) { b[rays + 14] = 0xFF, b[rays + 15] = 0xFF; });
  refused("root link", [&](auto& b) { put32(b, nodes + 40, 7); });
  refused("root fan-out", [&](auto& b) { b[nodes + 45] = std::uint8_t(kMaxWaveChildren + 1); });
  refused("a node's radius", [&](auto& b) { putF(b, nodes + 12, std::nanf("")); });
  refused("node kind", [&](auto& b) { b[nodes + 48 * path_leaf + 44] = 4; });
  refused("a leaf's path", [&](auto& b) {
    const std::uint16_t v = std::uint16_t(w.sheet[0].signature_count + 1);
    std::memcpy(&b[nodes + 48 * path_leaf + 46], &v, 2);
  });
  refused("a path on an internal node", [&](auto& b) { b[nodes + 46] = 1; });
  refused("a leaf outside the grid", [&](auto& b) { put32(b, nodes + 48 * path_leaf + 40, 64 * 64); });
  // Frustum nodes (format v4): none in a version-3 file, their reserved u16 zero, their f16
  // axis, slopes and offsets finite, the axis not zero.
  std::uint32_t frustum = w.sheet[0].node_count;
  for (std::uint32_t k = 0; k < w.sheet[0].node_count && frustum == w.sheet[0].node_count; ++k)
    if (w.node(0, k).frustum) frustum = k;
  ASSERT_LT(frustum, w.sheet[0].node_count) << "no frustum node";
  const std::uint64_t fn = nodes + 48 * std::uint64_t(frustum);
  {
    WavefrontPayload out;
    EXPECT_FALSE(parseWavefrontPayload(good.data(), good.size(), h, out, 3).ok()) << "a frustum node in a version-3 file";
  }
  auto put16 = [](std::vector<std::uint8_t>& b, std::uint64_t at, std::uint16_t v) { std::memcpy(&b[at], &v, 2); };
  refused("a frustum's reserved u16", [&](auto& b) { put16(b, fn + 18, 1); });
  refused("a frustum's zero axis", [&](auto& b) { put16(b, fn + 12, 0), put16(b, fn + 14, 0), put16(b, fn + 16, 0); });
  refused("a frustum's infinite axis", [&](auto& b) { put16(b, fn + 14, 0x7C00); });
  refused("a frustum's NaN slope", [&](auto& b) { put16(b, fn + 22, 0x7E00); });
  refused("a frustum's infinite offset", [&](auto& b) { put16(b, fn + 30, 0xFC00); });
  for (std::size_t cut = 0; cut < good.size(); cut += 1 + cut / 8) {
    WavefrontPayload out;
    EXPECT_FALSE(parseWavefrontPayload(good.data(), cut, h, out).ok()) << "cut at " << cut;
  }
  std::mt19937 rng(3);
  for (int k = 0; k < 3000; ++k) {
    std::vector<std::uint8_t> bad = good;
    for (int e = 0; e < 4; ++e) bad[rng() % bad.size()] = std::uint8_t(rng());
    WavefrontPayload out;
    if (parseWavefrontPayload(bad.data(), bad.size(), h, out).ok()) (void)out.node(0, 0);
  }
}

// encodeWaveNode is noexcept: it writes the 48 bytes in place and allocates nothing (it once built
// each node in a std::vector). Both node kinds, and the bytes decode to the node.
TEST(WavefrontPayload, NodesEncodeInPlaceWithoutAllocating) {
  WaveNode cone;
  cone.centre[0] = 0.5f, cone.radius = 0.25f, cone.cos_theta = 0.9f, cone.sin_theta = std::sqrt(1.0f - 0.81f);
  cone.dx_max = 0.125f, cone.dw_max = 0.0625f, cone.link = 7, cone.leaf = 0, cone.children = 4;
  WaveNode frustum = cone;
  frustum.frustum = true, frustum.radius = 0.0f, frustum.axis[0] = 0.5f;
  for (int k = 0; k < 4; ++k) frustum.slope[k] = 0.25f * float(k + 1), frustum.offset[k] = 0.5f;
  std::uint8_t bytes[2][kWaveNodeBytes];
  g_allocations = 0;
  g_counting = true;
  encodeWaveNode(cone, 1.0f, bytes[0]);
  encodeWaveNode(frustum, 1.0f, bytes[1]);
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  // Decoded through a payload-free view: WavefrontPayload::node reads sheet s's node array.
  WavefrontPayload w;
  w.sheets = 1;
  w.position_scale = 1.0f;
  w.sheet[0].nodes = &bytes[0][0];
  w.sheet[0].node_count = 2;
  const WaveNode a = w.node(0, 0), b = w.node(0, 1);
  EXPECT_EQ(a.radius, 0.25f);
  EXPECT_EQ(a.link, 7u);
  EXPECT_EQ(a.children, 4);
  EXPECT_FALSE(a.frustum);
  EXPECT_TRUE(b.frustum);
  EXPECT_EQ(b.slope[3], 1.0f);
  EXPECT_EQ(b.offset[2], 0.5f);
  EXPECT_EQ(b.dw_max, 0.0625f);
}

// The sheets of a parsed payload as the encoder's input, sheet 0's tree replaced by `nodes`.
std::vector<std::uint8_t> withTree(const WavefrontPayload& w, const std::vector<WaveNode>& nodes) {
  const std::size_t B = waveBlocksPerSide(w.rays);
  std::vector<WaveSheetBytes> sheets(w.sheets);
  for (std::uint32_t s = 0; s < w.sheets; ++s) {
    const WaveSheet& h = w.sheet[s];
    WaveSheetBytes& o = sheets[s];
    for (std::uint32_t k = 1; k <= h.signature_count; ++k) o.signatures.push_back(w.signature(s, k));
    o.blocks.assign(h.blocks, h.blocks + B * B * kBlockEntryBytes);
    o.rays.assign(h.rays, h.rays + std::size_t(h.ray_count) * w.ray_bytes);
    o.ghost_blocks.assign(h.ghost_blocks, h.ghost_blocks + B * B * kBlockEntryBytes);
    o.ghosts.assign(h.ghosts, h.ghosts + std::size_t(h.ghost_count) * w.ghost_bytes);
    for (std::uint32_t k = 0; k < h.node_count; ++k) o.nodes.push_back(w.node(s, k));
  }
  sheets[0].nodes = nodes;
  std::vector<std::uint8_t> out;
  encodeWavefrontPayload(w.rays, w.derivatives, w.position_scale, sheets, w.ray_bytes, out);
  return out;
}

// A tree within the reader's depth (16) and fan-out (32) whose depth-first walk needs a stack
// deeper than the lookups keep is refused, so that no walk, on the CPU or in the shaders, drops a
// subtree of a valid asset; one that needs exactly the stack is read. (The reader once accepted any
// tree 16 deep, a 497-entry walk, while the shaders kept 64 entries.) The shaders' CW_STACK is the
// format's kWaveStackSize.
TEST(WavefrontPayload, ShadersWalkTheTreesTheReaderAccepts) {
  std::ifstream inc(std::string(CAUSTICA_SOURCE_DIR) + "/runtime/shaders/caustica_wavefront.inc");
  const std::string text((std::istreambuf_iterator<char>(inc)), std::istreambuf_iterator<char>());
  const std::string decl = "CAUSTICA_CONST_UINT CW_STACK = ";
  const std::size_t at = text.find(decl);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(std::stoul(text.substr(at + decl.size())), kWaveStackSize);

  AssetHeader h;
  const std::vector<std::uint8_t> good = prismWavefrontPayload(h);
  WavefrontPayload w;
  ASSERT_TRUE(parseWavefrontPayload(good.data(), good.size(), h, w).ok());
  std::vector<WaveNode> leaves;
  for (std::uint32_t k = 0; k < w.sheet[0].node_count; ++k)
    if (w.node(0, k).leaf) leaves.push_back(w.node(0, k));
  ASSERT_FALSE(leaves.empty());
  // Three levels of 32 children in breadth-first order: the root's last child and that child's
  // child `inner` are internal, every other node a leaf; each internal node bounds as the root.
  // The walk then waits under 31 + inner siblings when `inner`'s 32 children are pushed.
  auto chain = [&](std::uint32_t inner) {
    std::vector<WaveNode> nodes;
    WaveNode internal = w.node(0, 0);
    auto add_internal = [&](std::uint32_t link) {
      internal.link = link, internal.children = 32, internal.leaf = 0, internal.path = 0;
      nodes.push_back(internal);
    };
    add_internal(1);
    for (std::uint32_t c = 0; c < 32; ++c) {
      if (c == 31) add_internal(33);
      else nodes.push_back(leaves[c % leaves.size()]);
    }
    for (std::uint32_t c = 0; c < 32; ++c) {
      if (c == inner) add_internal(65);
      else nodes.push_back(leaves[c % leaves.size()]);
    }
    for (std::uint32_t c = 0; c < 32; ++c) nodes.push_back(leaves[c % leaves.size()]);
    return withTree(w, nodes);
  };
  const std::vector<std::uint8_t> fits = chain(1), deep = chain(2);  // 31 + 1 + 32 = 64 entries; 65
  WavefrontPayload out;
  EXPECT_TRUE(parseWavefrontPayload(fits.data(), fits.size(), h, out).ok());
  const Status refused = parseWavefrontPayload(deep.data(), deep.size(), h, out);
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.message.find("deeper than a lookup's stack"), std::string::npos) << refused.message;
}

}  // namespace
}  // namespace caustica::format
