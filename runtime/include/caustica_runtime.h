/* Caustica runtime, C99 interface over caustica/runtime.h: opening assets (every source, each
 * with its verification), directional, point and spot lights, lookups one by one and in
 * batches, and the GPU lookup's data (frames, shell tables, grid textures, payload words).
 *
 * What it leaves out of the C++ API, which engines that need it call from C++: the fluence
 * channel and the in-scattering march (CausticAsset::fluenceAt, inscatter, fluenceStep), a
 * wavefront frame's beams (frameBeams, frameBlendedBeams, hasBeams) and their splat and
 * in-scattering (wavefront_splat.h, beam_inscatter.h; the light map of a plane is here:
 * caustica_light_map_*), its point index (wavefront_point_index.h), prepareSamples (an engine's own choice
 * of samples) and sampleValue; caustica_asset_info gives the header's fields.
 *
 * Handles are opaque; every function reports failure through its return value and never
 * aborts. Vectors are float[3]; matrices are float[16], column-major (OpenGL / GLM order).
 * Results are E_spec / E0 per RGB channel; zero outside the baked volume. */
#ifndef CAUSTICA_RUNTIME_H
#define CAUSTICA_RUNTIME_H

#include <stddef.h>
#include <stdint.h>

#include "caustica/version.h"

/* The shared library (BUILD_SHARED_LIBS) exports these functions and nothing else. */
#if defined(CAUSTICA_BUILDING_SHARED) || defined(CAUSTICA_SHARED)
#  if defined(_WIN32)
#    if defined(CAUSTICA_BUILDING_SHARED)
#      define CAUSTICA_API __declspec(dllexport)
#    else
#      define CAUSTICA_API __declspec(dllimport)
#    endif
#  else
#    define CAUSTICA_API __attribute__((visibility("default")))
#  endif
#else
#  define CAUSTICA_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef enum caustica_status {
  CAUSTICA_OK = 0,
  CAUSTICA_ERROR_IO = 1,
  CAUSTICA_ERROR_NOT_AN_ASSET = 2,
  CAUSTICA_ERROR_UNSUPPORTED_VERSION = 3,
  CAUSTICA_ERROR_TRUNCATED = 4,
  CAUSTICA_ERROR_CORRUPTED = 5,
  CAUSTICA_ERROR_INVALID_ARGUMENT = 6
} caustica_status;

typedef enum caustica_method {
  CAUSTICA_METHOD_NEAREST = 0,
  CAUSTICA_METHOD_BLEND = 1,
  CAUSTICA_METHOD_ROTATED = 2
} caustica_method;

typedef enum caustica_normal_mode {
  CAUSTICA_NORMAL_COSINE = 0,
  CAUSTICA_NORMAL_DIRECTION = 1
} caustica_normal_mode;

/* When payload checksums are verified (the metadata's always are, on open). */
typedef enum caustica_verify {
  CAUSTICA_VERIFY_UP_FRONT = 0,     /* on open: every payload read once */
  CAUSTICA_VERIFY_ON_FIRST_USE = 1  /* once per light sample, the first time caustica_prepare picks it */
} caustica_verify;

typedef enum caustica_wave_blend {
  CAUSTICA_WAVE_BLEND_CROSS_FADE = 0,
  CAUSTICA_WAVE_BLEND_PER_RAY = 1
} caustica_wave_blend;

/* The format's enums (formats/SPEC.md "HEAD"), with the same values. */
typedef enum caustica_volume_type {
  CAUSTICA_VOLUME_GRID = 1,      /* dense grid */
  CAUSTICA_VOLUME_SHELLS = 2,    /* concentric geodesic shells */
  CAUSTICA_VOLUME_SPARSE = 3,    /* cooked vdb bricks */
  CAUSTICA_VOLUME_WAVEFRONT = 4  /* exit rays and their beam tree */
} caustica_volume_type;

typedef enum caustica_encoding {
  CAUSTICA_ENCODING_FLOAT32 = 1, /* float RGB, octahedral u16 direction (16 bytes a cell) */
  CAUSTICA_ENCODING_HALF = 2,    /* half RGB, octahedral u16 direction (10 bytes) */
  CAUSTICA_ENCODING_RGB9E5 = 3,  /* shared-exponent RGB, octahedral u16 direction (8 bytes) */
  CAUSTICA_ENCODING_COMPACT = 4, /* wavefront only: zstd streams, decoded on first use into the half
                                    form (caustica_asset_payload hands out that decoded form) */
  CAUSTICA_ENCODING_SH = 5       /* grid, shells: one payload of spherical-harmonic coefficients over light
                                    directions, evaluated at the frame's light (CPU lookups only: no
                                    caustica_frame_gpu, no grid textures) */
} caustica_encoding;

typedef enum caustica_domain_type {
  CAUSTICA_DOMAIN_SPHERE = 0,  /* every light direction */
  CAUSTICA_DOMAIN_CONE = 1,    /* directions within a cone (a hemisphere is 90 degrees) */
  CAUSTICA_DOMAIN_LIST = 2     /* the listed directions only */
} caustica_domain_type;

typedef enum caustica_symmetry {
  CAUSTICA_SYMMETRY_NONE = 0,
  CAUSTICA_SYMMETRY_SPHERE = 1,  /* one sample serves every direction */
  CAUSTICA_SYMMETRY_AXIAL = 2    /* samples in one half-plane of the axis */
} caustica_symmetry;

typedef struct caustica_asset caustica_asset;

/* What an engine needs to know of an asset without parsing the file. Object space is the
 * caster's own coordinates. Filled by caustica_asset_get_info. */
typedef struct caustica_asset_info {
  uint32_t format_version;           /* of this file (1..caustica_format_version()) */
  caustica_volume_type volume_type;
  caustica_encoding encoding;
  uint32_t light_samples;
  uint32_t geodesic_level;           /* the samples are vertices of this geodesic sphere */
  uint32_t adaptive;                 /* 1: an adaptive subset (every vertex of base_level, some finer) */
  uint32_t base_level;
  caustica_symmetry symmetry;
  float symmetry_axis[3];            /* axial symmetry: unit axis */
  float centre[3];                   /* O, centre of the caster's bounding sphere */
  float bounding_radius;             /* r_b */
  float volume_radius;               /* grid half-width, outermost shell radius, or (wavefront) the
                                        distance from O beyond which lookups are zero */
  uint32_t resolution;               /* grid cells per axis; sparse: finest voxels per axis;
                                        wavefront: rays per side M */
  uint32_t shells;                   /* shells; wavefront: sheets */
  uint32_t shell_level;              /* geodesic level of every shell */
  uint32_t wavefront_derivatives;    /* 1: the rays carry light-direction derivatives */
  caustica_domain_type domain;       /* the light directions baked for; lookups outside clamp */
  float domain_axis[3];              /* cone: unit axis */
  float domain_cos_angle;            /* cone: cosine of the half-angle */
  uint32_t domain_directions;        /* list: how many (caustica_asset_domain_direction) */
  float metres_per_unit;
  uint64_t file_bytes;
} caustica_asset_info;

/* Options of caustica_prepare_options (the defaults are caustica_lookup_options_default's). */
typedef struct caustica_lookup_options {
  caustica_method method;            /* CAUSTICA_METHOD_ROTATED */
  caustica_normal_mode normal_mode;  /* CAUSTICA_NORMAL_DIRECTION */
  float delta;                       /* 0.05: lower bound of -w . n_fixed in the direction mode */
  caustica_wave_blend wave_blend;    /* CAUSTICA_WAVE_BLEND_CROSS_FADE */
} caustica_lookup_options;

/* What caustica_prepare decided for a frame. */
typedef struct caustica_frame_info {
  uint32_t valid;        /* 0: lookups return zero (see the flags) */
  uint32_t clamped;      /* the light was outside the light domain and moved to its edge */
  uint32_t corrupted;    /* a light sample it needs failed its checksum */
  uint32_t non_uniform;  /* the pose has non-uniform scale or shear */
  uint32_t count;        /* light samples blended (0..3) */
  uint32_t sample[3];    /* their indices */
  float weight[3];       /* their weights, summing to 1 */
  caustica_lookup_options options;
  float falloff;         /* point and spot lights: 1 / |S - O|^2 times the spot's profile; else 1 */
} caustica_frame_info;

/* A spot light's cone: full intensity within acos(cos_inner) of `axis` (unit, world, where the
 * spot points), none beyond acos(cos_outer), smoothstep between. */
typedef struct caustica_spot {
  float axis[3];
  float cos_inner, cos_outer;
} caustica_spot;

/* Per-frame state filled by caustica_prepare; plain data, may be shared between threads. */
typedef struct caustica_frame {
  uint64_t opaque[64];
} caustica_frame;

/* Open an asset; on failure *out is NULL and, when message is not NULL, a NUL-terminated
 * description is written into message[0..message_size). Files are memory-mapped; open_memory
 * copies the bytes; open_borrowed reads the caller's bytes in place (4-byte aligned), which must
 * stay alive and unchanged until caustica_asset_release. */
/* The library's version ("0.1.0"; CAUSTICA_VERSION_STRING is the headers'), the same as a
 * number (major * 10000 + minor * 100 + patch), and the newest asset format version it reads
 * (it reads every older one too). */
CAUSTICA_API const char* caustica_version(void);
CAUSTICA_API uint32_t caustica_version_number(void);
CAUSTICA_API uint32_t caustica_format_version(void);

/* Where an asset comes from, and when its payloads are verified: one descriptor for every source. */
typedef enum caustica_source {
  CAUSTICA_SOURCE_FILE = 0,     /* `path`, memory-mapped (read in where the OS cannot map it) */
  CAUSTICA_SOURCE_MEMORY = 1,   /* `data`, `size`: copied */
  CAUSTICA_SOURCE_BORROWED = 2  /* `data`, `size`, zero-copy: alive and unchanged until caustica_asset_release,
                                   4-byte aligned (16 for float sparse payloads in place) */
} caustica_source;
typedef struct caustica_open_desc {
  caustica_source source;
  const char* path;
  const void* data;
  size_t size;
  caustica_verify verify;
} caustica_open_desc;
/* Opens the asset `desc` names into *out (NULL on failure, with a one-line message). The
 * functions below are this for one source each. */
CAUSTICA_API caustica_status caustica_asset_open(const caustica_open_desc* desc, caustica_asset** out, char* message,
                                                 size_t message_size);
CAUSTICA_API caustica_status caustica_asset_open_file(const char* path, caustica_asset** out, char* message, size_t message_size);
CAUSTICA_API caustica_status caustica_asset_open_file_verify(const char* path, caustica_verify verify, caustica_asset** out,
                                                char* message, size_t message_size);
CAUSTICA_API caustica_status caustica_asset_open_memory(const void* data, size_t size, caustica_asset** out, char* message,
                                           size_t message_size);
CAUSTICA_API caustica_status caustica_asset_open_borrowed(const void* data, size_t size, caustica_verify verify, caustica_asset** out,
                                             char* message, size_t message_size);
CAUSTICA_API void caustica_asset_release(caustica_asset* asset);

/* Number of light samples in the asset (0 for NULL). */
CAUSTICA_API uint32_t caustica_asset_light_samples(const caustica_asset* asset);

/* The asset's description; info_size = sizeof(caustica_asset_info) (a later version may grow the
 * struct; it fills only what the caller's size holds). */
CAUSTICA_API caustica_status caustica_asset_get_info(const caustica_asset* asset, caustica_asset_info* info, size_t info_size);
/* Light sample `index`: its unit direction towards the light (object space) and its vertex index
 * on the geodesic sphere of geodesic_level (geodesic_index may be NULL). */
CAUSTICA_API caustica_status caustica_asset_light_sample(const caustica_asset* asset, uint32_t index, float direction[3],
                                                         uint32_t* geodesic_index);
/* Direction `index` of a list light domain. */
CAUSTICA_API caustica_status caustica_asset_domain_direction(const caustica_asset* asset, uint32_t index, float direction[3]);
/* Shell `index`'s radius (object units), innermost first. */
CAUSTICA_API caustica_status caustica_asset_shell_radius(const caustica_asset* asset, uint32_t index, float* radius);
/* The encoded bytes of light sample `index`, in place (valid until caustica_asset_release), for
 * upload to the GPU; their layout per volume type is formats/SPEC.md's ("SMPL" for grids and
 * shells, "Sparse payload", "Wavefront payload"). The sample's checksum is verified first when the asset
 * was opened with CAUSTICA_VERIFY_ON_FIRST_USE and it was not yet (CAUSTICA_ERROR_CORRUPTED). */
CAUSTICA_API caustica_status caustica_asset_payload(const caustica_asset* asset, uint32_t index, const void** data,
                                                    uint64_t* size);

/* Every light sample's payload back to back, for the one storage buffer the GPU lookup of vdb,
 * shells and wavefront assets reads (cb_word): sample s starts at word base_words[s] (the table
 * caustica_frame_gpu takes; base_words may be NULL), each padded to whole words. With out NULL
 * only *words is set (the buffer's size in 32-bit words); else *words must hold at least that.
 * Each sample's checksum is taken first, as for caustica_asset_payload. */
CAUSTICA_API caustica_status caustica_asset_pack_payloads(const caustica_asset* asset, uint32_t* out, uint64_t* words,
                                                          uint32_t* base_words);

/* Once per frame: light direction (towards the light) in world space, the object's pose (affine,
 * uniform scale: CAUSTICA_ERROR_INVALID_ARGUMENT otherwise). CAUSTICA_ERROR_CORRUPTED when a light
 * sample the frame needs fails its checksum. A frame works with the asset that prepared it only:
 * caustica_lookup with another asset gives zero. */
CAUSTICA_API caustica_status caustica_prepare(const caustica_asset* asset, const float light_dir_world[3],
                                 const float object_to_world[16], caustica_method method,
                                 caustica_normal_mode normal_mode, caustica_frame* frame);

/* The defaults of caustica_prepare: rotated, direction mode, delta 0.05, cross-fade. */
CAUSTICA_API caustica_lookup_options caustica_lookup_options_default(void);
/* caustica_prepare with every option. */
CAUSTICA_API caustica_status caustica_prepare_options(const caustica_asset* asset, const float light_dir_world[3],
                                                      const float object_to_world[16], const caustica_lookup_options* options,
                                                      caustica_frame* frame);
/* A point light at light_position_world (a spot light when spot is not NULL): lit from the
 * direction of the caster's bounding centre O, dimmed by 1 / |S - O|^2 (and the spot's profile
 * towards O), so that lookups give E / I for a light of intensity I (README "Point and spot
 * lights" measures the approximation against a true point light). CAUSTICA_ERROR_INVALID_ARGUMENT
 * when S lies inside the caster's bounding sphere. */
CAUSTICA_API caustica_status caustica_prepare_point(const caustica_asset* asset, const float light_position_world[3],
                                                    const float object_to_world[16], const caustica_lookup_options* options,
                                                    const caustica_spot* spot, caustica_frame* frame);
/* What a prepared frame holds (CAUSTICA_ERROR_INVALID_ARGUMENT for NULL). */
CAUSTICA_API caustica_status caustica_frame_get_info(const caustica_frame* frame, caustica_frame_info* info);

/* Per receiver point: world position and unit world normal. */
CAUSTICA_API void caustica_lookup(const caustica_asset* asset, const caustica_frame* frame, const float p[3], const float n[3],
                     float rgb[3]);
/* caustica_lookup for count points (3 floats each, packed); grid assets go eight points at a time
 * with SIMD where the CPU has AVX2, with the same results to the bit. */
CAUSTICA_API void caustica_lookup_batch(const caustica_asset* asset, const caustica_frame* frame, size_t count, const float* p,
                           const float* n, float* rgb);

/* ---- The GPU lookup (runtime/shaders/caustica_lookup.glsl and .hlsl; README "Integrating the
 * runtime"). A frame as a plain struct for a uniform buffer: std140 and std430 alike, since every
 * member is a 16-byte vector (matrices as three column vectors). The shaders' CausticaFrame
 * mirrors it member for member (tests/test_gpu_lookup.cpp checks every offset on the device). */
typedef struct caustica_gpu_frame {
  uint32_t info[4];         /* x: samples blended (0..3), y: caustica_volume_type, z: caustica_normal_mode,
                               w: caustica_encoding */
  uint32_t samples[4];      /* xyz: the light sample of each slot (the textures or payload to read) */
  float weight[4];          /* xyz: each slot's weight (they sum to the frame's falloff: 1 for a
                               directional light) */
  float lattice[4];         /* x: delta, y: cells (grid) or finest voxels (sparse) per axis n,
                               z: cell size h = 2 R / n, w: the volume radius R (object units) */
  float volume_from_world[3][3][4]; /* slot k, column c: v = volume_from_world p + offset, volume
                                       coordinates (cells, centres on integers) from world */
  float offset[3][4];
  float normal_from_world[3][3][4]; /* slot k, column c: the sample's frame from world, for normals;
                                       wavefronts: [k][0][3], [k][1][3] the slot's derivative angles */
  uint32_t base[4];         /* sparse: each slot's payload offset, in 32-bit words, in the caller's
                               buffer of payloads (caustica_frame_gpu's sample_base_words) */
} caustica_gpu_frame;

/* Fills `out` from a prepared frame of any asset (an invalid frame gives
 * count 0). sample_base_words (may be NULL: all 0): per light sample, where the caller put its
 * payload, in 32-bit words, in the buffer the shader reads through cb_word (all kinds but grids).
 * For shells, lattice is (delta, shell count, 0, outermost radius) and the maps give p' - O; for
 * wavefronts (delta, rays per side M, ray spacing 2 r_b / M, reach) and the maps give p' - O.
 * CAUSTICA_ERROR_INVALID_ARGUMENT for NULL asset, frame or out, and for a spherical-harmonic asset
 * (CAUSTICA_ENCODING_SH: no shader evaluates its fit yet). */
CAUSTICA_API caustica_status caustica_frame_gpu(const caustica_asset* asset, const caustica_frame* frame,
                                                const uint32_t* sample_base_words, caustica_gpu_frame* out);

/* Shells: the tables the GPU's hierarchical locate reads (caustica_shell_word in
 * caustica_lookup.glsl), 32-bit words, little-endian:
 *   [0] geodesic level L of the shells, [1] vertices V, [2] shells S, [3] word offset of the faces F;
 *   [4, 4 + S) the shell radii (float, innermost first); from 4 + S, V vertices as 4 floats
 *   (x, y, z, 0; the geodesic vertex order of the payload); from F, the faces of every level
 *   0..L as 4 words (a, b, c, 0), level k at F + 4 * 20 (4^k - 1) / 3 (the children of face f of
 *   level k are 4f..4f+3 of level k + 1, the fourth the central one).
 * With out NULL only *bytes is set; else *bytes must hold at least that. */
CAUSTICA_API caustica_status caustica_shell_tables(const caustica_asset* asset, void* out, uint64_t* bytes);

/* Dense grids as 3D textures, sampled with hardware trilinear filtering (linear filter,
 * clamp-to-edge addressing, texture coordinates (v + 1/2) / n). Per light sample two textures of
 * n^3 texels, x fastest (the payload's order): g per channel in a format that holds the asset's
 * encoding exactly, and the luminance-weighted mean direction (lum = (r + g + b) / 3 times the
 * octahedral decode before normalisation, in half floats): its linear filter is the CPU's sum. */
typedef enum caustica_texel_format {
  CAUSTICA_TEXEL_RGBA16F = 1, /* VK_FORMAT_R16G16B16A16_SFLOAT, GL_RGBA16F, DXGI_FORMAT_R16G16B16A16_FLOAT: 8 bytes */
  CAUSTICA_TEXEL_RGBA32F = 2, /* VK_FORMAT_R32G32B32A32_SFLOAT, GL_RGBA32F, DXGI_FORMAT_R32G32B32A32_FLOAT: 16 bytes */
  CAUSTICA_TEXEL_RGB9E5 = 3   /* VK_FORMAT_E5B9G9R9_UFLOAT_PACK32, GL_RGB9_E5, DXGI_FORMAT_R9G9B9E5_SHAREDEXP: 4 bytes */
} caustica_texel_format;

typedef struct caustica_grid_textures {
  uint32_t resolution;               /* n: width, height and depth */
  caustica_texel_format rgb_format;  /* half: RGBA16F, float: RGBA32F, rgb9e5: RGB9E5 (alpha 0) */
  caustica_texel_format dir_format;  /* RGBA16F (alpha 0) */
  uint64_t rgb_bytes, dir_bytes;     /* of one light sample's texture */
} caustica_grid_textures;

/* The textures of a grid asset (CAUSTICA_ERROR_INVALID_ARGUMENT for other volume types). */
CAUSTICA_API caustica_status caustica_grid_texture_layout(const caustica_asset* asset, caustica_grid_textures* out);
/* Writes light sample `index`'s two textures (rgb_bytes and dir_bytes; either may be NULL). The
 * sample's checksum is taken first, as for caustica_asset_payload. */
CAUSTICA_API caustica_status caustica_grid_texture_fill(const caustica_asset* asset, uint32_t index, void* rgb, void* dir);

/* ---- Light maps of wavefront assets (caustica/wavefront_light_map.h): the exact mean of
 * caustica_lookup over every texel of a square on a receiver plane, from the frame's beams; what
 * an engine makes for its floors and walls when the light or the pose changes, instead of a
 * lookup per pixel. A map object keeps its buffers from one frame to the next. One map serves one
 * frame at a time; distinct maps may run on distinct threads at once. */
typedef struct caustica_light_map caustica_light_map;

typedef struct caustica_plane_desc {
  float centre[3];      /* the square's centre, world space */
  float normal[3];      /* its lit side (need not be unit) */
  float up_hint[3];     /* not parallel to the normal: up = normal x right, right = up_hint x normal (normalised) */
  float extent;         /* half the square's side, world units (> 0) */
  uint32_t resolution;  /* texels a side (1 .. 8192) */
} caustica_plane_desc;

/* *out a new map (CAUSTICA_ERROR_INVALID_ARGUMENT for NULL; CAUSTICA_ERROR_IO when out of memory). */
CAUSTICA_API caustica_status caustica_light_map_create(caustica_light_map** out);
CAUSTICA_API void caustica_light_map_release(caustica_light_map* map);
/* The plane's texel axes as the map lays them out: texel (i, j) (j rows from the top) is centred at
 * centre + extent ((2 i + 1) / res - 1) right + extent (1 - (2 j + 1) / res) up. */
CAUSTICA_API caustica_status caustica_plane_axes(const caustica_plane_desc* plane, float right[3], float up[3]);
/* The whole map on the calling thread: rgb (resolution^2 x 3 floats, row by row from the top) gets
 * E/E0 per texel, zero beyond the asset's reach. CAUSTICA_ERROR_INVALID_ARGUMENT for NULL, a
 * degenerate plane, an asset without beams (every kind but wavefronts) or a frame not of this
 * asset; CAUSTICA_ERROR_CORRUPTED when a sample of the frame fails its checksum (the map is then
 * zero); CAUSTICA_ERROR_IO when out of memory. */
CAUSTICA_API caustica_status caustica_light_map_render(caustica_light_map* map, const caustica_asset* asset,
                                                       const caustica_frame* frame, const caustica_plane_desc* plane, float* rgb);
/* The same in steps for the engine's job system (with bands 0, the default that render uses, one
 * band per 16 rows,
 * the same bits; the partition into bands is part of the bits, the threads and order are not):
 * begin (one thread) gives the sample steps and the bands; add_sample(k) for k < sample_steps,
 * from any threads at once; bin (one thread); splat_band(b) for b < bands, from any threads at
 * once, each writing its own rows of rgb. */
CAUSTICA_API caustica_status caustica_light_map_begin(caustica_light_map* map, const caustica_asset* asset, const caustica_frame* frame,
                                                      const caustica_plane_desc* plane, uint32_t bands, uint32_t* sample_steps,
                                                      uint32_t* bands_out);
CAUSTICA_API caustica_status caustica_light_map_add_sample(caustica_light_map* map, uint32_t k);
CAUSTICA_API caustica_status caustica_light_map_bin(caustica_light_map* map);
CAUSTICA_API void caustica_light_map_splat_band(caustica_light_map* map, uint32_t band, float* rgb);

/* ---- Light maps of UV-mapped receiver meshes (caustica/wavefront_mesh_light_map.h): texel (i, j)
 * of a resolution^2 texture gets the mean of caustica_lookup over the part of the mesh's surface
 * its UV square covers (each triangle flat, lit from the side its corners turn counter-clockwise
 * around), zero where no triangle covers it or its centre maps beyond the asset's reach. UV (0, 0)
 * is the texture's top-left corner (glTF's convention); UVs must not overlap. The mesh is copied
 * by begin (or render). Threads and buffers as for caustica_light_map. */
typedef struct caustica_mesh_light_map caustica_mesh_light_map;

typedef struct caustica_mesh_desc {
  const float* positions;   /* 3 floats a vertex, world space */
  const float* uvs;         /* 2 floats a vertex */
  uint32_t vertex_count;
  const uint32_t* indices;  /* 3 a triangle */
  uint32_t triangle_count;
} caustica_mesh_desc;

CAUSTICA_API caustica_status caustica_mesh_light_map_create(caustica_mesh_light_map** out);
CAUSTICA_API void caustica_mesh_light_map_release(caustica_mesh_light_map* map);
/* The whole texture on the calling thread: rgb (resolution^2 x 3 floats, row by row from the top).
 * CAUSTICA_ERROR_INVALID_ARGUMENT for NULL, a resolution of 0 or over 16384, an index out of
 * range, a position or UV that is not finite, an asset without beams or a frame not of this asset;
 * CAUSTICA_ERROR_CORRUPTED when a sample of the frame fails its checksum (the texture is then
 * zero); CAUSTICA_ERROR_IO when out of memory. */
CAUSTICA_API caustica_status caustica_mesh_light_map_render(caustica_mesh_light_map* map, const caustica_asset* asset,
                                                            const caustica_frame* frame, const caustica_mesh_desc* mesh,
                                                            uint32_t resolution, float* rgb);
/* The same in steps, as caustica_light_map_begin and the rest. */
CAUSTICA_API caustica_status caustica_mesh_light_map_begin(caustica_mesh_light_map* map, const caustica_asset* asset,
                                                           const caustica_frame* frame, const caustica_mesh_desc* mesh, uint32_t resolution,
                                                           uint32_t bands, uint32_t* sample_steps, uint32_t* bands_out);
CAUSTICA_API caustica_status caustica_mesh_light_map_add_sample(caustica_mesh_light_map* map, uint32_t k);
CAUSTICA_API caustica_status caustica_mesh_light_map_bin(caustica_mesh_light_map* map);
CAUSTICA_API void caustica_mesh_light_map_splat_band(caustica_mesh_light_map* map, uint32_t band, float* rgb);

#ifdef __cplusplus
}
#endif
#endif /* CAUSTICA_RUNTIME_H */
