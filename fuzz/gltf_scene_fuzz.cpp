// libFuzzer target: the glTF scene reader (gltf_scene.h) on arbitrary bytes, .gltf JSON or .glb,
// and what each node it accepts becomes. It must accept or throw Error with a message; any other
// exception, crash or sanitizer report is a bug.
#include <cstdint>
#include <string>

#include "caustica/baker/error.h"
#include "caustica/baker/gltf_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const caustica::GltfScene scene = caustica::parseGltfScene(bytes, "fuzz.gltf");
    for (const caustica::GltfNode& n : scene.nodes)
      if (caustica::gltfCasterOf(n).why.empty()) __builtin_trap();  // every choice says why
  } catch (const caustica::Error& e) {
    if (e.what()[0] == '\0') __builtin_trap();  // errors always say what is wrong
  }
  return 0;
}
