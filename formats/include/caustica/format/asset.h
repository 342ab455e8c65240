#pragma once
// Caustica asset format v5 (v1 to v4 still read): the in-memory model of a baked caustic asset.
// The byte layout is specified in formats/SPEC.md; asset_reader.h and asset_writer.h move it
// between bytes and this model. Standard library only: a game engine links this.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace caustica::format {

inline constexpr char kMagic[8] = {'C', 'A', 'U', 'S', 'T', 'I', 'C', 'A'};
inline constexpr std::uint32_t kFormatVersion = 5;        // what the writer writes (v3: wavefront samples; v4: frustum
                                                           //   nodes; v5: the header's channels, the fluence channel)
inline constexpr std::uint32_t kOldestReadableVersion = 1;  // v1: no MESH section

// Limits shared by the scene parser, the baker and the reader (one constant each).
inline constexpr std::uint32_t kMaxGridResolution = 1024;    // dense grid cells per axis (1024^3 x 10 B = 10 GiB a sample)
inline constexpr std::uint32_t kMaxSparseResolution = 4096;  // vdb: finest voxels per axis (sparse: memory follows the light)
inline constexpr std::uint32_t kMaxShells = 1024;
inline constexpr std::uint32_t kMaxShellLevel = 8;           // 655362 vertices a shell
inline constexpr std::uint32_t kMaxLightLevel = 8;           // 655362 light samples

enum class MaterialType : std::uint32_t { Dielectric = 1, Metal = 2 };
// Sparse: the cooked brick layout of a `vdb` volume (brick_layout.h), sized per light sample.
// Wavefront (v3): the exit rays of a ray grid and their beam tree (wavefront_layout.h), sized per
// light sample; grid_resolution holds the rays per side M, shell_count the sheets.
enum class VolumeType : std::uint32_t { Grid = 1, Shells = 2, Sparse = 3, Wavefront = 4 };
// Payload encodings (cell_encoding.h): RGB as float32, half or shared-exponent, then an
// octahedral direction.
// CompactWave: wavefront payloads only, predicted integers in zstd streams (wavefront_compact.h),
// decoded by the runtime into the HalfRgbOct16 form before any lookup reads a record.
// HarmonicHalf: grid and shell volumes fitted over light directions with spherical harmonics
// ([003] §4): one payload for every light direction, per cell the order^2 coefficients of RGB
// and of the luminance-weighted direction (harmonicOrder below; SPEC.md "Spherical-harmonic payload").
enum class Encoding : std::uint32_t { Float32RgbOct16 = 1, HalfRgbOct16 = 2, Rgb9e5Oct16 = 3, CompactWave = 4, HarmonicHalf = 5 };
// The encoding's name as `caustica info` (and the Python module's info) print it.
[[nodiscard]] constexpr const char* encodingName(Encoding e) noexcept {
  return e == Encoding::HalfRgbOct16 ? "half_rgb_oct16" : e == Encoding::Rgb9e5Oct16 ? "rgb9e5_oct16"
       : e == Encoding::CompactWave ? "compact_wavefront" : e == Encoding::HarmonicHalf ? "sh_half" : "float32_rgb_oct16";
}
// The encoding of the records a lookup reads: a compact payload's decoded form is half.
[[nodiscard]] constexpr Encoding recordEncoding(Encoding e) noexcept { return e == Encoding::CompactWave ? Encoding::HalfRgbOct16 : e; }
// Caster symmetry (scene key bake.symmetry). Sphere: one light sample serves every direction.
// Axial: samples at polar angles theta_k = pi k / (K - 1) in the half-plane spanned by the axis
// and a reference direction (section AXIS); the lookup rotates about the axis exactly.
enum class Symmetry : std::uint32_t { None = 0, Sphere = 1, Axial = 2 };

// Section tags (four ASCII characters, little-endian).
inline constexpr std::uint32_t fourcc(const char (&s)[5]) {
  return std::uint32_t(std::uint8_t(s[0])) | std::uint32_t(std::uint8_t(s[1])) << 8 |
         std::uint32_t(std::uint8_t(s[2])) << 16 | std::uint32_t(std::uint8_t(s[3])) << 24;
}
inline constexpr std::uint32_t kTagHeader = fourcc("HEAD");
inline constexpr std::uint32_t kTagLights = fourcc("LDIR");
inline constexpr std::uint32_t kTagRadii = fourcc("RADI");
inline constexpr std::uint32_t kTagSample = fourcc("SMPL");
inline constexpr std::uint32_t kTagDomain = fourcc("DOMN");
inline constexpr std::uint32_t kTagAxis = fourcc("AXIS");
inline constexpr std::uint32_t kTagMesh = fourcc("MESH");  // v2
inline constexpr std::uint32_t kTagHierarchy = fourcc("LHIE");  // v3: adaptive light samples
inline constexpr std::uint32_t kTagShard = fourcc("SHRD");      // v5: a shard of a bake (caustica merge)

struct SymmetryAxis {
  std::array<float, 3> axis{0, 0, 1};       // unit
  std::array<float, 3> reference{1, 0, 0};  // unit, perpendicular to the axis: theta is measured
                                            // from the axis towards it (samples' half-plane)
};

// The set of light directions an asset was baked for (scene key bake.lights.domain). Lookups
// outside it clamp to its edge. A hemisphere is a cone of 90 degrees.
enum class DomainType : std::uint32_t { Sphere = 0, Cone = 1, List = 2 };
struct LightDomain {
  DomainType type = DomainType::Sphere;
  std::array<float, 3> axis{0, 0, 1};  // cone: unit axis
  float cos_angle = -1.0f;             // cone: cosine of the half-angle
  std::vector<std::array<float, 3>> directions;  // list: unit directions
};

// Adaptive light samples (section LHIE, v3; scene key bake.lights.adaptive): the samples are a
// subset of the vertices of the geodesic sphere of geodesic_level holding every vertex of
// base_level. The hierarchy is implied by that set: a face of level k < geodesic_level is split
// into its four children exactly when the midpoints of its three edges are samples; a leaf face
// may hold the midpoints of one or two of its edges (a finer neighbour's vertices), which the
// lookup's triangulation of the leaf includes, so that it stays continuous across every edge.
// The baker keeps neighbouring leaves within one level (SPEC.md "LHIE").
struct LightHierarchy {
  bool adaptive = false;        // false: no LHIE section, uniform samples
  std::uint32_t base_level = 0;  // every vertex of this level is a sample
};

// A shard of a bake (section SHRD, v5; `caustica bake --shard I/N`): a container holding the light
// samples of one shard, with the whole bake's header and metadata. Sample k of the shard (its
// k-th LDIR entry and SMPL section) is sample indices[k] of the whole asset of `total` samples.
// `caustica merge` joins the shards of one bake into the asset; the runtime refuses a shard.
struct ShardRecord {
  bool present = false;           // false: a whole asset, no SHRD section
  std::uint32_t index = 0;        // I, 0 <= I < count
  std::uint32_t count = 1;        // N
  std::uint32_t total = 0;        // light samples of the whole asset
  std::vector<std::uint32_t> indices;  // strictly increasing, < total, one per light sample of the shard
};

// What the caster's mesh file was and what the baker repaired (section MESH, v2; mesh casters
// only). Mirrors the baker's MeshReport (baker/include/caustica/baker/mesh_topology.h).
struct MeshRecord {
  std::uint64_t file_vertices = 0, file_faces = 0, vertices = 0, triangles = 0;
  std::uint64_t dropped_faces = 0, degenerate_triangles = 0, boundary_edges = 0, non_manifold_edges = 0;
  std::uint64_t inconsistent_edges = 0, flipped_triangles = 0, components = 0;
  std::uint32_t normals = 0;       // shading normals used: 1 file, 2 smooth, 3 flat
  float crease_deg = 0;            // smooth: the crease angle
  std::uint32_t file_normals = 0;  // the file had: 0 none, 1 one per face, 2 per vertex
  std::uint32_t importer_warnings = 0;  // warnings the importer gave (faces it dropped itself, ...)
};
inline constexpr std::size_t kMeshRecordBytes = 11 * 8 + 4 * 4;

// Everything needed to interpret the payloads. Object space = the caster's own coordinates.
struct AssetHeader {
  std::array<float, 3> centre{0, 0, 0};  // O, centre of the caster's bounding sphere
  float bounding_radius = 1;             // r_b
  float metres_per_unit = 1;             // units of object space
  MaterialType material = MaterialType::Dielectric;
  std::array<float, 3> ior{1.5f, 1.5f, 1.5f};
  std::array<float, 3> absorption{0, 0, 0};  // per object unit
  std::array<float, 3> reflectance{0, 0, 0};
  std::uint32_t geodesic_level = 0;  // light samples are vertices of this geodesic sphere
  VolumeType volume_type = VolumeType::Grid;
  Encoding encoding = Encoding::Float32RgbOct16;
  float volume_radius = 3;            // object units: grid half-width, outermost shell radius, or
                                      // (wavefront) the distance from O beyond which lookups are zero
  std::uint32_t grid_resolution = 0;  // cells per axis (grid; sparse: of the finest voxels; wavefront: rays M)
  std::uint32_t shell_count = 0;      // shells (wavefront: sheets)
  std::uint32_t shell_level = 0;      // geodesic level of every shell
  std::uint64_t photons_per_sample = 0;
  std::uint64_t seed = 0;
  std::uint32_t max_bounces = 0;
  std::uint32_t fresnel = 0;  // 1: Fresnel splitting on, 0: ideal transmission
  Symmetry symmetry = Symmetry::None;
  std::uint32_t lod_levels = 0;  // sparse: voxel sizes used, 1..3 (voxel, 2 voxel, 4 voxel)
  std::uint64_t scene_hash = 0;  // hash of everything that affects one light sample's payload
  std::uint32_t channels = 0;    // v5: kChannelFluence, or 0 (v1-v4 assets: 0)
  // v5: the extinction per object unit of the medium the fluence channel's light was attenuated by
  // along its path since it left the caster (the bake scene's medium; 0: none, the runtime
  // estimates that path itself).
  std::array<float, 3> light_extinction{0, 0, 0};
};

// A spherical-harmonic asset's order L (bands 0..L-1, L^2 coefficients a cell and channel), held
// in the header's lod_levels (which dense volumes otherwise leave 0); 0 for any other encoding.
inline constexpr std::uint32_t kMaxHarmonicOrder = 8;
[[nodiscard]] constexpr std::uint32_t harmonicOrder(const AssetHeader& h) noexcept {
  return h.encoding == Encoding::HarmonicHalf ? h.lod_levels : 0u;
}
// Bytes of one harmonic cell: L^2 coefficients x (r, g, b, and the luminance-weighted direction
// x, y, z) as IEEE binary16.
[[nodiscard]] constexpr std::uint64_t harmonicCellBytes(std::uint32_t order) noexcept { return std::uint64_t(order) * order * 6 * 2; }

// Channels beyond the irradiance g (header field `channels`, v5). With kChannelFluence a volume's
// payload (grid, shells, sparse) holds a second set of cells after the first, in the same order
// (sparse: the same bricks): the fluence F/E0, the track length per unit volume without the
// cosine, per channel, and the mean propagation direction. What a participating medium scatters
// (docs/DESIGN.md "Volume caustics").
inline constexpr std::uint32_t kChannelFluence = 1u;

// Serialized size of AssetHeader: 128 bytes in v1 to v4, 144 from v5 (SPEC.md, section HEAD).
inline constexpr std::size_t kHeaderBytesV4 = 128;
inline constexpr std::size_t kHeaderBytes = 144;
// The cell sets one payload of a dense or sparse volume holds: 1, or 2 with the fluence channel.
[[nodiscard]] constexpr std::uint32_t cellSets(const AssetHeader& h) noexcept {
  return (h.channels & kChannelFluence) != 0 ? 2u : 1u;
}

struct LightSample {
  std::uint32_t geodesic_index = 0;     // vertex index on the geodesic sphere of geodesic_level
  std::array<float, 3> direction{0, 0, 1};  // unit vector towards the light, object space
};
inline constexpr std::size_t kLightSampleBytes = 16;

// One stored value: g = E_spec / E0 per channel, and the mean propagation direction of the
// deposited light (octahedral, runtime/octahedral.h). 16 bytes, no padding.
struct Cell {
  float rgb[3];
  std::uint16_t dir[2];
};
static_assert(sizeof(Cell) == 16, "Cell must be 16 bytes");

// Light samples of an axially symmetric asset: K = 5 * 2^level + 1 polar angles pi k / (K - 1).
[[nodiscard]] constexpr std::uint32_t axialSampleCount(std::uint32_t level) noexcept { return 5u * (1u << level) + 1u; }

// Number of cells (grid) or vertices (all shells) one light sample stores; 0 for sparse and
// wavefront samples, whose payloads are sized by their content.
[[nodiscard]] std::uint64_t cellsPerSample(const AssetHeader& h) noexcept;
// Number of vertices of a geodesic sphere of `level`: 10 * 4^level + 2.
[[nodiscard]] constexpr std::uint64_t geodesicVertexCount(std::uint32_t level) noexcept {
  return 10ull * (1ull << (2 * level)) + 2ull;
}
// The level at which geodesic vertex `index` first appears (its vertices are the first
// geodesicVertexCount(level) of every finer level).
[[nodiscard]] constexpr std::uint32_t geodesicLevelOf(std::uint64_t index) noexcept {
  std::uint32_t level = 0;
  while (index >= geodesicVertexCount(level)) ++level;
  return level;
}

enum class ErrorCode : int {
  Ok = 0,
  IoError,
  NotAnAsset,        // wrong magic: a foreign file
  UnsupportedVersion,
  Truncated,
  Corrupted,         // checksum mismatch or inconsistent sizes
  InvalidArgument,
};

struct Status {
  ErrorCode code = ErrorCode::Ok;
  std::string message;
  [[nodiscard]] bool ok() const noexcept { return code == ErrorCode::Ok; }
  static Status success() { return {}; }
};

}  // namespace caustica::format
