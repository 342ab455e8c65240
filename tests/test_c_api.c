/* The C99 interface, used exactly as an engine binding C would: only caustica_runtime.h.
 * Opens a valid asset and looks it up, then feeds truncated, corrupted and foreign buffers and
 * NULL arguments: every one must give an error status and no crash (run under ASan by
 * ./run.sh test --sanitize). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "caustica_runtime.h"

static int passed = 0, failed = 0;
#define CHECK(cond)                                                   \
  do {                                                                \
    if (cond) {                                                       \
      ++passed;                                                       \
    } else {                                                          \
      ++failed;                                                       \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                 \
  } while (0)

static unsigned char* read_file(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  unsigned char* data = (unsigned char*)malloc((size_t)n);
  *size = fread(data, 1, (size_t)n, f);
  fclose(f);
  return data;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_c_api ASSET\n");
    return 2;
  }
  const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const float light[3] = {0.0f, 0.0f, 1.0f};
  char message[256];

  /* A valid asset from a file and from memory. */
  caustica_asset* asset = NULL;
  CHECK(caustica_asset_open_file(argv[1], &asset, message, sizeof message) == CAUSTICA_OK);
  CHECK(asset != NULL);
  CHECK(caustica_asset_light_samples(asset) == 12);
  caustica_frame frame;
  CHECK(caustica_prepare(asset, light, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) ==
        CAUSTICA_OK);
  /* Behind the ball on the axis the lens focuses light: a bright value. */
  const float p[3] = {0.0f, 0.0f, -2.5f}, n[3] = {0.0f, 0.0f, 1.0f};
  float rgb[3] = {-1, -1, -1};
  caustica_lookup(asset, &frame, p, n, rgb);
  CHECK(rgb[0] > 1.0f && isfinite(rgb[0]));
  float pts[6] = {0, 0, -2.5f, 0, 0, 10}, nrm[6] = {0, 0, 1, 0, 0, 1}, out[6];
  caustica_lookup_batch(asset, &frame, 2, pts, nrm, out);
  CHECK(out[0] == rgb[0] && out[3] == 0.0f); /* the second point is outside the volume */
  CHECK(caustica_prepare(asset, light, identity, (caustica_method)7, CAUSTICA_NORMAL_DIRECTION, &frame) ==
        CAUSTICA_ERROR_INVALID_ARGUMENT);
  const float zero[3] = {0, 0, 0};
  CHECK(caustica_prepare(asset, zero, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_COSINE, &frame) ==
        CAUSTICA_ERROR_INVALID_ARGUMENT);
  caustica_lookup(asset, &frame, p, n, rgb); /* an invalid frame gives zero, no crash */
  CHECK(rgb[0] == 0.0f);
  /* A non-uniform scale or a shear would distort the stored light: refused. */
  const float stretched[16] = {1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const float sheared[16] = {1, 0, 0, 0, 0.3f, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const float doubled[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
  CHECK(caustica_prepare(asset, light, stretched, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) ==
        CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(caustica_prepare(asset, light, sheared, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) ==
        CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(caustica_prepare(asset, light, doubled, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) == CAUSTICA_OK);
  /* A frame belongs to the asset that prepared it: another one (even of the same file) gives zero. */
  caustica_asset* other = NULL;
  CHECK(caustica_asset_open_file(argv[1], &other, message, sizeof message) == CAUSTICA_OK);
  CHECK(caustica_prepare(asset, light, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) == CAUSTICA_OK);
  caustica_lookup(other, &frame, p, n, rgb);
  CHECK(rgb[0] == 0.0f);
  caustica_lookup(asset, &frame, p, n, rgb);
  CHECK(rgb[0] > 1.0f);
  caustica_asset_release(other);

  /* Versions: the library's, the headers', and the format it reads. */
  CHECK(strcmp(caustica_version(), CAUSTICA_VERSION_STRING) == 0);
  CHECK(caustica_version_number() ==
        (uint32_t)(CAUSTICA_VERSION_MAJOR * 10000 + CAUSTICA_VERSION_MINOR * 100 + CAUSTICA_VERSION_PATCH));
  CHECK(caustica_format_version() == CAUSTICA_FORMAT_VERSION);

  /* What an engine queries: both fixtures are the unit glass ball at the origin, level 0 (12
   * samples), no symmetry, a volume of radius 3; the grid has 16^3 half cells, the wavefront 64
   * rays a side with derivatives (tests/data/tiny_*.json). */
  caustica_asset_info info;
  memset(&info, 0xAB, sizeof info);
  CHECK(caustica_asset_get_info(asset, &info, sizeof info) == CAUSTICA_OK);
  const int wavefront = info.volume_type == CAUSTICA_VOLUME_WAVEFRONT;
  /* tiny_compact.json: a wavefront asset in the compact encoding (decoded on first use). */
  const int compact = info.encoding == CAUSTICA_ENCODING_COMPACT;
  CHECK(info.volume_type == CAUSTICA_VOLUME_GRID || wavefront);
  CHECK(info.format_version == caustica_format_version());
  CHECK(info.light_samples == 12 && info.geodesic_level == 0 && info.adaptive == 0 && info.base_level == 0);
  CHECK(info.symmetry == CAUSTICA_SYMMETRY_NONE && info.domain == CAUSTICA_DOMAIN_SPHERE && info.domain_directions == 0);
  CHECK(info.centre[0] == 0.0f && info.centre[1] == 0.0f && info.centre[2] == 0.0f);
  CHECK(fabsf(info.bounding_radius - 1.0f) < 1e-5f && info.volume_radius == 3.0f);
  CHECK(info.resolution == (wavefront ? 64u : 16u));
  CHECK(info.wavefront_derivatives == (wavefront ? 1u : 0u));
  CHECK(info.encoding == (compact ? CAUSTICA_ENCODING_COMPACT : CAUSTICA_ENCODING_HALF)); /* the default of both, or asked for */
  CHECK(!compact || wavefront);
  CHECK(info.file_bytes > 0 && info.metres_per_unit > 0.0f);
  /* A caller compiled against a smaller struct gets only what it holds. */
  unsigned char head[12];
  memset(head, 0xCD, sizeof head);
  CHECK(caustica_asset_get_info(asset, (caustica_asset_info*)head, 8) == CAUSTICA_OK);
  CHECK(memcmp(head, &info, 8) == 0 && head[8] == 0xCD && head[11] == 0xCD);
  CHECK(caustica_asset_get_info(NULL, &info, sizeof info) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  for (uint32_t k = 0; k < info.light_samples; ++k) {
    float d[3];
    uint32_t vertex = 99;
    CHECK(caustica_asset_light_sample(asset, k, d, &vertex) == CAUSTICA_OK);
    CHECK(fabsf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - 1.0f) < 1e-5f && vertex < 12);
  }
  float dir[3], radius = 0.0f;
  CHECK(caustica_asset_light_sample(asset, 12, dir, NULL) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(caustica_asset_domain_direction(asset, 0, dir) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(caustica_asset_shell_radius(asset, 0, &radius) == CAUSTICA_ERROR_INVALID_ARGUMENT); /* no shells */

  /* Frames: the options go in, and come back with what prepare decided. */
  caustica_lookup_options opt = caustica_lookup_options_default();
  CHECK(opt.method == CAUSTICA_METHOD_ROTATED && opt.normal_mode == CAUSTICA_NORMAL_DIRECTION && opt.delta == 0.05f &&
        opt.wave_blend == CAUSTICA_WAVE_BLEND_CROSS_FADE);
  caustica_frame_info fi;
  const float between[3] = {0.3030f, 0.5051f, 0.8081f}; /* inside a face: three samples, none at weight 0 */
  CHECK(caustica_prepare_options(asset, between, identity, &opt, &frame) == CAUSTICA_OK);
  CHECK(caustica_frame_get_info(&frame, &fi) == CAUSTICA_OK);
  CHECK(fi.valid == 1 && fi.clamped == 0 && fi.corrupted == 0 && fi.non_uniform == 0 && fi.count == 3);
  CHECK(fabsf(fi.weight[0] + fi.weight[1] + fi.weight[2] - 1.0f) < 1e-5f && fi.options.delta == 0.05f);
  CHECK(fi.sample[0] < 12 && fi.sample[1] < 12 && fi.sample[2] < 12);
  float same[3];
  caustica_lookup(asset, &frame, p, n, same); /* the defaults are caustica_prepare's */
  CHECK(caustica_prepare(asset, between, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) == CAUSTICA_OK);
  caustica_lookup(asset, &frame, p, n, rgb);
  CHECK(same[0] == rgb[0] && same[2] == rgb[2]);
  opt.method = CAUSTICA_METHOD_NEAREST;
  opt.delta = 0.2f;
  CHECK(caustica_prepare_options(asset, light, identity, &opt, &frame) == CAUSTICA_OK);
  CHECK(caustica_frame_get_info(&frame, &fi) == CAUSTICA_OK);
  CHECK(fi.count == 1 && fi.weight[0] == 1.0f && fi.options.method == CAUSTICA_METHOD_NEAREST && fi.options.delta == 0.2f);
  opt.delta = 0.0f;
  CHECK(caustica_prepare_options(asset, light, identity, &opt, &frame) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(caustica_frame_get_info(&frame, &fi) == CAUSTICA_OK && fi.valid == 0);
  opt.delta = 0.05f;
  opt.wave_blend = (caustica_wave_blend)5;
  CHECK(caustica_prepare_options(asset, light, identity, &opt, &frame) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(caustica_prepare_options(asset, light, identity, NULL, &frame) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(caustica_frame_get_info(NULL, &fi) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  /* A light outside a domain would be clamped; this asset has none, so no light is. */
  const float below[3] = {0.0f, 0.0f, -1.0f};
  CHECK(caustica_prepare(asset, below, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) == CAUSTICA_OK);
  CHECK(caustica_frame_get_info(&frame, &fi) == CAUSTICA_OK && fi.clamped == 0);

  /* Payload bytes for upload: a dense grid is cells x 10 bytes (half encoding); a wavefront
   * payload starts with its header's M (formats/SPEC.md). */
  const void* payload = NULL;
  uint64_t payload_size = 0;
  CHECK(caustica_asset_payload(asset, 0, &payload, &payload_size) == CAUSTICA_OK);
  if (wavefront) {
    uint32_t m = 0;
    memcpy(&m, payload, 4);
    CHECK(m == 64 && payload_size > 64u * 16u);
  } else {
    CHECK(payload_size == 16u * 16u * 16u * 10u);
  }
  CHECK(caustica_asset_payload(asset, 12, &payload, &payload_size) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(payload == NULL && payload_size == 0);
  /* All payloads in one buffer of words: each sample's bytes at its base, in order, padded. */
  {
    uint64_t words = 0, short_words = 0;
    uint32_t bases[12];
    CHECK(caustica_asset_pack_payloads(asset, NULL, &words, bases) == CAUSTICA_OK && words > 0 && bases[0] == 0);
    uint32_t* packed = (uint32_t*)malloc(words * 4);
    short_words = words - 1;
    CHECK(caustica_asset_pack_payloads(asset, packed, &short_words, NULL) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    CHECK(caustica_asset_pack_payloads(asset, packed, &words, NULL) == CAUSTICA_OK);
    int same = 1;
    for (uint32_t k = 0; k < 12; ++k) {
      CHECK(caustica_asset_payload(asset, k, &payload, &payload_size) == CAUSTICA_OK);
      same &= memcmp(packed + bases[k], payload, payload_size) == 0;
      same &= (k + 1 < 12 ? bases[k + 1] : words) == bases[k] + (payload_size + 3) / 4;
    }
    CHECK(same);
    free(packed);
    CHECK(caustica_asset_pack_payloads(NULL, NULL, &words, NULL) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  }

  /* The GPU's frame and textures (tests/test_gpu_lookup.cpp runs them on the device). */
  caustica_gpu_frame gpu;
  caustica_grid_textures textures;
  CHECK(caustica_prepare(asset, between, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) == CAUSTICA_OK);
  if (wavefront) {
    CHECK(caustica_frame_gpu(asset, &frame, NULL, &gpu) == CAUSTICA_OK);
    CHECK(gpu.info[1] == CAUSTICA_VOLUME_WAVEFRONT && gpu.lattice[1] == 64.0f && fabsf(gpu.lattice[2] - 2.0f / 64.0f) < 1e-6f &&
          gpu.lattice[3] == 3.0f);
    CHECK(gpu.normal_from_world[0][0][3] != 0.0f || gpu.normal_from_world[0][1][3] != 0.0f); /* between samples: angles */
    CHECK(caustica_grid_texture_layout(asset, &textures) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  } else {
    CHECK(caustica_frame_gpu(asset, &frame, NULL, &gpu) == CAUSTICA_OK);
    CHECK(gpu.info[0] == 3 && gpu.info[1] == CAUSTICA_VOLUME_GRID && gpu.info[2] == CAUSTICA_NORMAL_DIRECTION &&
          gpu.info[3] == CAUSTICA_ENCODING_HALF);
    CHECK(gpu.lattice[0] == 0.05f && gpu.lattice[1] == 16.0f && gpu.lattice[2] == 6.0f / 16.0f && gpu.lattice[3] == 3.0f);
    CHECK(fabsf(gpu.weight[0] + gpu.weight[1] + gpu.weight[2] - 1.0f) < 1e-5f && gpu.base[0] == 0);
    const uint32_t bases[12] = {100, 101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111};
    CHECK(caustica_frame_gpu(asset, &frame, bases, &gpu) == CAUSTICA_OK);
    CHECK(gpu.base[0] == 100 + gpu.samples[0] && gpu.base[2] == 100 + gpu.samples[2]);
    CHECK(caustica_grid_texture_layout(asset, &textures) == CAUSTICA_OK);
    CHECK(textures.resolution == 16 && textures.rgb_format == CAUSTICA_TEXEL_RGBA16F && textures.dir_format == CAUSTICA_TEXEL_RGBA16F);
    CHECK(textures.rgb_bytes == 16u * 16u * 16u * 8u && textures.dir_bytes == 16u * 16u * 16u * 8u);
    /* The rgb texels are the payload's half channels, alpha zero. */
    uint16_t* rgb_texels = (uint16_t*)malloc(textures.rgb_bytes);
    CHECK(caustica_grid_texture_fill(asset, 0, rgb_texels, NULL) == CAUSTICA_OK);
    CHECK(caustica_asset_payload(asset, 0, &payload, &payload_size) == CAUSTICA_OK);
    int same = 1;
    for (size_t t = 0; t < 16u * 16u * 16u; ++t)
      same &= memcmp(rgb_texels + 4 * t, (const unsigned char*)payload + 10 * t, 6) == 0 && rgb_texels[4 * t + 3] == 0;
    CHECK(same);
    free(rgb_texels);
    CHECK(caustica_grid_texture_fill(asset, 12, NULL, NULL) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  }
  /* Point and spot lights: the direction from O, 1 / d^2, the spot's profile towards O. */
  {
    const float at5[3] = {0.0f, 0.0f, 5.0f}, inside[3] = {0.1f, 0.0f, 0.0f};
    caustica_lookup_options po = caustica_lookup_options_default();
    CHECK(caustica_prepare_point(asset, at5, identity, &po, NULL, &frame) == CAUSTICA_OK);
    CHECK(caustica_frame_get_info(&frame, &fi) == CAUSTICA_OK && fabsf(fi.falloff - 1.0f / 25.0f) < 1e-7f);
    float near_rgb[3], dir_rgb[3];
    caustica_lookup(asset, &frame, p, n, near_rgb);
    CHECK(caustica_prepare_options(asset, light, identity, &po, &frame) == CAUSTICA_OK); /* the same direction, (0, 0, 1) */
    caustica_lookup(asset, &frame, p, n, dir_rgb);
    CHECK(dir_rgb[0] > 0.0f && fabsf(near_rgb[0] - dir_rgb[0] / 25.0f) <= 1e-6f * dir_rgb[0]);
    CHECK(caustica_prepare_point(asset, inside, identity, &po, NULL, &frame) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    caustica_spot spot = {{0.0f, 0.0f, -1.0f}, 0.95f, 0.9f}; /* pointing at O from (0, 0, 5) */
    CHECK(caustica_prepare_point(asset, at5, identity, &po, &spot, &frame) == CAUSTICA_OK);
    CHECK(caustica_frame_get_info(&frame, &fi) == CAUSTICA_OK && fabsf(fi.falloff - 1.0f / 25.0f) < 1e-7f);
    spot.axis[0] = 1.0f, spot.axis[2] = 0.0f; /* pointing away: dark */
    CHECK(caustica_prepare_point(asset, at5, identity, &po, &spot, &frame) == CAUSTICA_OK);
    CHECK(caustica_frame_get_info(&frame, &fi) == CAUSTICA_OK && fi.falloff == 0.0f);
    spot.cos_inner = 0.5f; /* inner must be inside outer */
    CHECK(caustica_prepare_point(asset, at5, identity, &po, &spot, &frame) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    if (!wavefront) {
      CHECK(caustica_prepare_point(asset, at5, identity, &po, NULL, &frame) == CAUSTICA_OK);
      CHECK(caustica_frame_gpu(asset, &frame, NULL, &gpu) == CAUSTICA_OK);
      CHECK(fabsf(gpu.weight[0] + gpu.weight[1] + gpu.weight[2] - 1.0f / 25.0f) < 1e-6f); /* the shader's weights carry it */
    }
  }
  uint64_t table_bytes = 0;
  CHECK(caustica_shell_tables(asset, NULL, &table_bytes) == CAUSTICA_ERROR_INVALID_ARGUMENT); /* not shells */
  CHECK(caustica_frame_gpu(NULL, &frame, NULL, &gpu) == CAUSTICA_ERROR_INVALID_ARGUMENT);

  /* Light maps (wavefront assets only): a 32^2 square of half-width 1 at z = -1.5 behind the ball
   * (the lens's paraxial focus), lit along -z. */
  {
    caustica_light_map* map = NULL;
    CHECK(caustica_light_map_create(NULL) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    CHECK(caustica_light_map_create(&map) == CAUSTICA_OK && map != NULL);
    caustica_plane_desc plane = {{0.0f, 0.0f, -1.5f}, {0.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f}, 1.0f, 32};
    float right[3], up[3];
    CHECK(caustica_plane_axes(&plane, right, up) == CAUSTICA_OK);
    CHECK(right[0] == 1.0f && right[1] == 0.0f && up[1] == 1.0f && up[0] == 0.0f); /* up_hint x normal, normal x right */
    const float between[3] = {0.05f, 0.1f, 0.9937f}; /* inside a face of the level-0 sphere: three samples */
    CHECK(caustica_prepare(asset, between, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) == CAUSTICA_OK);
    float* image = (float*)malloc(sizeof(float) * 3 * 32 * 32);
    float* stepped = (float*)malloc(sizeof(float) * 3 * 32 * 32);
    const caustica_status made = caustica_light_map_render(map, asset, &frame, &plane, image);
    if (wavefront) {
      CHECK(made == CAUSTICA_OK);
      /* Energy: the ball (no Fresnel, no absorption) passes the flux of its cross-section, pi E0,
       * and the square catches at most that (1e-4: the float sums of ~10^4 beams); measured 0.905 pi
       * (the rest: light on triangles split between paths that no beam holds, and what falls beside
       * the square), held to 0.85 pi: a lost sample or a wrong texel area is far below. */
      double total = 0.0, peak = 0.0;
      int finite = 1;
      for (int i = 0; i < 3 * 32 * 32; i += 3) {
        finite = finite && isfinite(image[i]) && image[i] >= 0.0f;
        total += image[i] * (2.0 / 32) * (2.0 / 32);
        if (image[i] > peak) peak = image[i];
      }
      CHECK(finite);
      CHECK(total <= 3.14159265 * (1.0 + 1e-4) && total > 0.85 * 3.14159265);
      CHECK(peak > 1.0); /* near the focus the light is concentrated */
      /* The steps, in any order, give the same bits (bands 0: render's, one per 16 rows). */
      uint32_t steps = 0, bands = 0;
      CHECK(caustica_light_map_begin(map, asset, &frame, &plane, 0, &steps, &bands) == CAUSTICA_OK);
      CHECK(steps == 3 && bands == 2); /* the frame's samples; 32 rows, one band per 16 */
      for (uint32_t k = steps; k-- > 0;) CHECK(caustica_light_map_add_sample(map, k) == CAUSTICA_OK);
      CHECK(caustica_light_map_add_sample(map, steps) == CAUSTICA_ERROR_INVALID_ARGUMENT);
      CHECK(caustica_light_map_bin(map) == CAUSTICA_OK);
      for (uint32_t b = bands; b-- > 0;) caustica_light_map_splat_band(map, b, stepped);
      caustica_light_map_splat_band(map, bands, stepped); /* out of range: ignored */
      CHECK(memcmp(image, stepped, sizeof(float) * 3 * 32 * 32) == 0);
      /* The same square as a UV-mapped mesh of two triangles (texel (i, j) on pixel (i, j)): the
       * plane's map within 1e-4 of its peak (the pieces cut at the diagonal round differently:
       * measured ~1e-6), and its steps in reverse order to the bit. */
      const float corners[12] = {-1.0f, 1.0f, -1.5f, 1.0f, 1.0f, -1.5f, 1.0f, -1.0f, -1.5f, -1.0f, -1.0f, -1.5f};
      const float uvs[8] = {0.0f, 0.0f, 1.0f, 0.0f, 1.0f, 1.0f, 0.0f, 1.0f};
      const uint32_t triangles[6] = {0, 3, 2, 0, 2, 1}; /* counter-clockwise seen from +z, the lit side */
      const caustica_mesh_desc quad = {corners, uvs, 4, triangles, 2};
      caustica_mesh_light_map* mesh_map = NULL;
      CHECK(caustica_mesh_light_map_create(&mesh_map) == CAUSTICA_OK && mesh_map != NULL);
      float* texture = (float*)malloc(sizeof(float) * 3 * 32 * 32);
      CHECK(caustica_mesh_light_map_render(mesh_map, asset, &frame, &quad, 32, texture) == CAUSTICA_OK);
      float worst = 0.0f;
      for (int i = 0; i < 3 * 32 * 32; ++i) worst = fabsf(texture[i] - image[i]) > worst ? fabsf(texture[i] - image[i]) : worst;
      CHECK(worst <= 1e-4f * (float)peak);
      CHECK(caustica_mesh_light_map_begin(mesh_map, asset, &frame, &quad, 32, 0, &steps, &bands) == CAUSTICA_OK);
      for (uint32_t k = steps; k-- > 0;) CHECK(caustica_mesh_light_map_add_sample(mesh_map, k) == CAUSTICA_OK);
      CHECK(caustica_mesh_light_map_bin(mesh_map) == CAUSTICA_OK);
      for (uint32_t b = bands; b-- > 0;) caustica_mesh_light_map_splat_band(mesh_map, b, stepped);
      CHECK(memcmp(texture, stepped, sizeof(float) * 3 * 32 * 32) == 0);
      /* Bad meshes: each refused. */
      const uint32_t out_of_range[6] = {0, 3, 2, 0, 2, 4};
      caustica_mesh_desc bad_mesh = quad;
      bad_mesh.indices = out_of_range;
      CHECK(caustica_mesh_light_map_render(mesh_map, asset, &frame, &bad_mesh, 32, texture) == CAUSTICA_ERROR_INVALID_ARGUMENT);
      bad_mesh = quad, bad_mesh.uvs = NULL;
      CHECK(caustica_mesh_light_map_render(mesh_map, asset, &frame, &bad_mesh, 32, texture) == CAUSTICA_ERROR_INVALID_ARGUMENT);
      CHECK(caustica_mesh_light_map_render(mesh_map, asset, &frame, &quad, 0, texture) == CAUSTICA_ERROR_INVALID_ARGUMENT);
      CHECK(caustica_mesh_light_map_render(mesh_map, asset, &frame, NULL, 32, texture) == CAUSTICA_ERROR_INVALID_ARGUMENT);
      CHECK(caustica_mesh_light_map_add_sample(mesh_map, 0) == CAUSTICA_ERROR_INVALID_ARGUMENT); /* no map begun */
      caustica_mesh_light_map_splat_band(NULL, 0, texture);
      free(texture);
      caustica_mesh_light_map_release(mesh_map);
      caustica_mesh_light_map_release(NULL);
    } else {
      CHECK(made == CAUSTICA_ERROR_INVALID_ARGUMENT); /* no beams in a grid */
    }
    /* Bad arguments: each refused. */
    CHECK(caustica_light_map_render(NULL, asset, &frame, &plane, image) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    CHECK(caustica_light_map_render(map, NULL, &frame, &plane, image) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    CHECK(caustica_light_map_render(map, asset, &frame, &plane, NULL) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    caustica_plane_desc bad = plane;
    bad.up_hint[1] = 0.0f, bad.up_hint[2] = 1.0f; /* parallel to the normal */
    CHECK(caustica_light_map_render(map, asset, &frame, &bad, image) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    bad = plane, bad.extent = 0.0f;
    CHECK(caustica_plane_axes(&bad, right, up) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    bad = plane, bad.resolution = 0;
    CHECK(caustica_light_map_render(map, asset, &frame, &bad, image) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    bad = plane, bad.centre[0] = NAN;
    CHECK(caustica_light_map_render(map, asset, &frame, &bad, image) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    CHECK(caustica_light_map_bin(NULL) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    caustica_light_map_splat_band(NULL, 0, image);
    free(image);
    free(stepped);
    caustica_light_map_release(map);
    caustica_light_map_release(NULL);
  }
  caustica_asset_release(asset);

  size_t size = 0;
  unsigned char* bytes = read_file(argv[1], &size);
  CHECK(bytes != NULL && size > 1000);
  CHECK(caustica_asset_open_memory(bytes, size, &asset, message, sizeof message) == CAUSTICA_OK);
  caustica_asset_release(asset);
  /* Borrowed bytes are read in place: a payload points into the caller's buffer. */
  CHECK(caustica_asset_open_borrowed(bytes, size, CAUSTICA_VERIFY_ON_FIRST_USE, &asset, message, sizeof message) == CAUSTICA_OK);
  {
    const void* in_place = NULL;
    uint64_t n_bytes = 0;
    CHECK(caustica_asset_payload(asset, 11, &in_place, &n_bytes) == CAUSTICA_OK);
    if (!compact) {
      CHECK((const unsigned char*)in_place > bytes && (const unsigned char*)in_place + n_bytes <= bytes + size);
    } else { /* the decoded half form, the runtime's own copy, larger than the whole file's share */
      CHECK(in_place != NULL && ((const unsigned char*)in_place < bytes || (const unsigned char*)in_place >= bytes + size));
      CHECK(n_bytes > size / 12);
    }
  }
  caustica_asset_release(asset);

  /* One descriptor for every source and verification: each gives the file's lookups to the bit. */
  {
    const float light_dir[3] = {0.3030f, 0.5051f, 0.8081f}, p[3] = {0.1f, -0.2f, -2.1f}, n[3] = {0.0f, 0.0f, 1.0f};
    float want[3] = {0, 0, 0};
    caustica_asset* ref = NULL;
    caustica_frame f;
    CHECK(caustica_asset_open_file(argv[1], &ref, message, sizeof message) == CAUSTICA_OK);
    CHECK(caustica_prepare(ref, light_dir, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &f) == CAUSTICA_OK);
    caustica_lookup(ref, &f, p, n, want);
    caustica_asset_release(ref);
    const caustica_source sources[3] = {CAUSTICA_SOURCE_FILE, CAUSTICA_SOURCE_MEMORY, CAUSTICA_SOURCE_BORROWED};
    for (int k = 0; k < 3; ++k)
      for (int v = 0; v < 2; ++v) {
        caustica_open_desc d;
        memset(&d, 0, sizeof d);
        d.source = sources[k];
        d.path = argv[1];
        d.data = bytes;
        d.size = size;
        d.verify = v == 0 ? CAUSTICA_VERIFY_UP_FRONT : CAUSTICA_VERIFY_ON_FIRST_USE;
        caustica_asset* a = NULL;
        CHECK(caustica_asset_open(&d, &a, message, sizeof message) == CAUSTICA_OK);
        float got[3] = {-1, -1, -1};
        CHECK(caustica_prepare(a, light_dir, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &f) == CAUSTICA_OK);
        caustica_lookup(a, &f, p, n, got);
        CHECK(memcmp(got, want, sizeof got) == 0);
        caustica_asset_release(a);
      }
    caustica_open_desc bad;
    memset(&bad, 0, sizeof bad);
    caustica_asset* none = (caustica_asset*)1;
    CHECK(caustica_asset_open(NULL, &none, message, sizeof message) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    bad.source = CAUSTICA_SOURCE_FILE; /* no path */
    CHECK(caustica_asset_open(&bad, &none, message, sizeof message) == CAUSTICA_ERROR_INVALID_ARGUMENT);
    bad.source = (caustica_source)7;
    CHECK(caustica_asset_open(&bad, &none, message, sizeof message) == CAUSTICA_ERROR_INVALID_ARGUMENT && none == NULL);
    bad.source = CAUSTICA_SOURCE_MEMORY, bad.verify = (caustica_verify)9;
    CHECK(caustica_asset_open(&bad, &none, message, sizeof message) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  }

  /* Borrowed bytes (read in place) with each sample's checksum on first use: a flipped byte in the
   * middle of the file (inside a payload: they are most of it) lets the asset open, and the frames
   * that need that sample report the corruption; the others work. A flip into a field the reader
   * validates at opening (a wavefront ray's path index, a tree link) is refused there instead, so
   * the flip moves on until it lands in plain data; up front, every flip is refused. */
  unsigned char* mine = (unsigned char*)malloc(size);
  memcpy(mine, bytes, size);
  CHECK(caustica_asset_open_borrowed(mine, size, (caustica_verify)9, &asset, message, sizeof message) ==
        CAUSTICA_ERROR_INVALID_ARGUMENT);
  caustica_status deferred = CAUSTICA_ERROR_CORRUPTED;
  for (size_t at = size / 2; at < size / 2 + 64 && deferred != CAUSTICA_OK; ++at) {
    mine[at] ^= 0x21;
    CHECK(caustica_asset_open_borrowed(mine, size, CAUSTICA_VERIFY_UP_FRONT, &asset, message, sizeof message) ==
          CAUSTICA_ERROR_CORRUPTED);
    deferred = caustica_asset_open_borrowed(mine, size, CAUSTICA_VERIFY_ON_FIRST_USE, &asset, message, sizeof message);
    if (deferred != CAUSTICA_OK) mine[at] ^= 0x21;
  }
  CHECK(deferred == CAUSTICA_OK);
  int corrupted = 0, fine = 0;
  for (int k = 0; k < 200; ++k) {
    const float z = -1.0f + (2.0f * (float)k + 1.0f) / 200.0f, r = sqrtf(1.0f - z * z), phi = 2.39996323f * (float)k;
    const float dir[3] = {r * cosf(phi), r * sinf(phi), z}; /* a Fibonacci sphere of light directions */
    const caustica_status st = caustica_prepare(asset, dir, identity, CAUSTICA_METHOD_NEAREST, CAUSTICA_NORMAL_DIRECTION, &frame);
    corrupted += st == CAUSTICA_ERROR_CORRUPTED;
    fine += st == CAUSTICA_OK;
  }
  CHECK(corrupted > 0 && fine > 0 && corrupted + fine == 200);
  /* The corrupted sample's bytes are not handed out for upload either. */
  int bad_payloads = 0;
  for (uint32_t k = 0; k < caustica_asset_light_samples(asset); ++k) {
    const void* d = NULL;
    uint64_t n_bytes = 0;
    bad_payloads += caustica_asset_payload(asset, k, &d, &n_bytes) == CAUSTICA_ERROR_CORRUPTED;
  }
  CHECK(bad_payloads == 1);
  caustica_asset_release(asset);
  free(mine);

  /* Every truncation is an error. */
  int truncations_rejected = 1;
  for (size_t len = 0; len < size; len += (len < 512 ? 1 : 4099)) {
    unsigned char* cut = (unsigned char*)malloc(len ? len : 1);
    memcpy(cut, bytes, len);
    caustica_status s = caustica_asset_open_memory(cut, len, &asset, message, sizeof message);
    if (s == CAUSTICA_OK || asset != NULL || message[0] == '\0') truncations_rejected = 0;
    free(cut);
  }
  CHECK(truncations_rejected);

  /* Corruption anywhere in the checksummed sections is an error. */
  int corruptions_rejected = 0, corruptions = 0;
  for (size_t at = 40; at < size; at += 1021) {
    unsigned char* bad = (unsigned char*)malloc(size);
    memcpy(bad, bytes, size);
    bad[at] ^= 0x5A;
    ++corruptions;
    corruptions_rejected += caustica_asset_open_memory(bad, size, &asset, message, sizeof message) != CAUSTICA_OK;
    if (asset) caustica_asset_release(asset);
    free(bad);
  }
  CHECK(corruptions_rejected >= corruptions - 1); /* at most one flip may land in padding */
  CHECK(caustica_asset_open_memory("GIF89a.......................................", 40, &asset, message,
                                   sizeof message) == CAUSTICA_ERROR_NOT_AN_ASSET);
  CHECK(strstr(message, "not a Caustica asset") != NULL);

  /* NULL arguments. */
  CHECK(caustica_asset_open_file(NULL, &asset, NULL, 0) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(caustica_asset_open_file(argv[1], NULL, message, sizeof message) == CAUSTICA_ERROR_INVALID_ARGUMENT);
  CHECK(caustica_asset_open_file("/nonexistent/x.caustic", &asset, message, sizeof message) == CAUSTICA_ERROR_IO);
  CHECK(asset == NULL);
  CHECK(caustica_prepare(NULL, light, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) ==
        CAUSTICA_ERROR_INVALID_ARGUMENT);
  caustica_lookup(NULL, NULL, p, n, rgb);
  CHECK(rgb[0] == 0.0f);
  caustica_asset_release(NULL);
  free(bytes);

  printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
