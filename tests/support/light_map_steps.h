#pragma once
// A begun light map's three steps (wavefront_light_map.h, wavefront_mesh_light_map.h) in reverse
// order, from threads of their own when `threads` (the results must not depend on the order or the
// threads): its res x res image, every texel first set to -1 so that one left unwritten shows.
#include <cstddef>
#include <thread>
#include <vector>

#include <glm/vec3.hpp>
#include <gtest/gtest.h>

namespace caustica::testing {

template <class Map>
std::vector<glm::vec3> lightMapStepsInReverse(Map& map, int res, bool threads) {
  std::vector<glm::vec3> image(std::size_t(res) * std::size_t(res), glm::vec3(-1.0f));
  std::vector<std::thread> pool;
  for (int k = map.sampleSteps() - 1; k >= 0; --k) {
    if (threads) pool.emplace_back([&map, k] { EXPECT_TRUE(map.addSample(k)); });
    else EXPECT_TRUE(map.addSample(k));
  }
  for (std::thread& t : pool) t.join();
  pool.clear();
  EXPECT_TRUE(map.bin());
  for (int b = map.bands() - 1; b >= 0; --b) {
    if (threads) pool.emplace_back([&map, &image, b] { map.splatBand(b, image.data()); });
    else map.splatBand(b, image.data());
  }
  for (std::thread& t : pool) t.join();
  return image;
}

}  // namespace caustica::testing
