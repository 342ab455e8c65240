// A game's C++ code against the static library: the same as consumer.c through caustica/runtime.h.
#include <cstdio>
#include <iostream>
#include <string>

#include <glm/geometric.hpp>

#include <caustica/runtime.h>
#include <caustica/version.h>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: consumer_cpp ASSET LX LY LZ < points\n");
    return 2;
  }
  caustica::CausticAsset asset;
  if (const caustica::Status s = asset.openFile(argv[1]); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message.c_str());
    return 1;
  }
  const glm::vec3 light(std::stof(argv[2]), std::stof(argv[3]), std::stof(argv[4]));
  const caustica::CausticFrame frame = asset.prepare(light, glm::mat4(1.0f));
  if (!frame.valid) return 1;
  glm::vec3 p, n;
  while (std::cin >> p.x >> p.y >> p.z >> n.x >> n.y >> n.z) {
    const glm::vec3 rgb = asset.lookup(frame, p, glm::normalize(n));
    std::printf("%.9g %.9g %.9g\n", double(rgb.x), double(rgb.y), double(rgb.z));
  }
  std::fprintf(stderr, "caustica %s\n", CAUSTICA_VERSION_STRING);
  return 0;
}
