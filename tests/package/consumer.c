/* A game's C code: open an asset, prepare a frame, look up receiver points read from stdin
 * ("px py pz nx ny nz" per line), print "r g b" per point as `caustica query` does. */
#include <stdio.h>
#include <string.h>

#include <caustica_runtime.h>

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: consumer_c ASSET LX LY LZ < points\n");
    return 2;
  }
  if (strcmp(caustica_version(), CAUSTICA_VERSION_STRING) != 0 || caustica_format_version() != CAUSTICA_FORMAT_VERSION) {
    fprintf(stderr, "library %s (format %u) against headers %s (format %d)\n", caustica_version(),
            (unsigned)caustica_format_version(), CAUSTICA_VERSION_STRING, CAUSTICA_FORMAT_VERSION);
    return 1;
  }
  char message[256];
  caustica_asset* asset = NULL;
  if (caustica_asset_open_file(argv[1], &asset, message, sizeof message) != CAUSTICA_OK) {
    fprintf(stderr, "%s\n", message);
    return 1;
  }
  caustica_asset_info info;
  caustica_asset_get_info(asset, &info, sizeof info);
  fprintf(stderr, "caustica %s: %u light samples, volume type %d\n", caustica_version(), (unsigned)info.light_samples,
          (int)info.volume_type);
  float light[3];
  for (int k = 0; k < 3; ++k) sscanf(argv[2 + k], "%f", &light[k]);
  const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  caustica_frame frame;
  if (caustica_prepare(asset, light, identity, CAUSTICA_METHOD_ROTATED, CAUSTICA_NORMAL_DIRECTION, &frame) != CAUSTICA_OK) {
    fprintf(stderr, "prepare failed\n");
    return 1;
  }
  float v[6];
  while (scanf("%f %f %f %f %f %f", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) == 6) {
    float rgb[3];
    caustica_lookup(asset, &frame, v, v + 3, rgb);
    printf("%.9g %.9g %.9g\n", (double)rgb[0], (double)rgb[1], (double)rgb[2]);
  }
  caustica_asset_release(asset);
  return 0;
}
