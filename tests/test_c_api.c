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
  caustica_asset_release(asset);

  size_t size = 0;
  unsigned char* bytes = read_file(argv[1], &size);
  CHECK(bytes != NULL && size > 1000);
  CHECK(caustica_asset_open_memory(bytes, size, &asset, message, sizeof message) == CAUSTICA_OK);
  caustica_asset_release(asset);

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
