#pragma once
// Baked assets of the analytic glass ball (R = 1, n = 1.5, no Fresnel), shared by the runtime tests.
#include <cstdio>
#include <string>

#include "caustica/runtime.h"
#include "support/bake_fixture.h"

namespace caustica::testing {

inline CausticAsset bakeRuntimeAsset(const SceneDesc& scene, const std::string& name) {
  Baker baker(scene, BakeOptions{0, 0});
  const std::string path = tempPath(name);
  (void)baker.bakeToFile(path, nullptr);
  CausticAsset asset;
  const Status s = asset.openFile(path);
  std::remove(path.c_str());
  if (!s.ok()) throw std::runtime_error(s.message);
  return asset;
}

inline SceneDesc sphereAssetScene(format::VolumeType type) {
  SceneDesc s = glassSphereScene(1.5f, 64, 3.0f);
  s.bake.volume.type = type;
  s.bake.volume.shells = 24;
  s.bake.volume.level = 5;
  s.bake.photons = 300000;
  return s;
}

}  // namespace caustica::testing
