# runtime: what a game links. Standard library, GLM and formats only.
add_library(caustica_runtime STATIC
  src/geodesic_sphere.cpp
  src/caustic_asset.cpp
  src/light_domain.cpp
  src/brick_volume.cpp
  src/wavefront_splat.cpp
  src/wavefront_rays.cpp
  src/wavefront_lookup.cpp
  src/wavefront_blend.cpp
  src/c_api.cpp)
target_include_directories(caustica_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(caustica_runtime PUBLIC caustica_formats glm::glm)
caustica_strict_warnings(caustica_runtime)
