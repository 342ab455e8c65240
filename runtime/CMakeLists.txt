# runtime: what a game links. Standard library, GLM, formats and (through formats) zstd only.
set(CAUSTICA_RUNTIME_SOURCES
  src/geodesic_sphere.cpp
  src/spherical_harmonics.cpp
  src/caustic_asset.cpp
  src/light_sample_choice.cpp
  src/volumes/volume_registry.cpp
  src/volumes/grid_volume.cpp
  src/volumes/sparse_volume.cpp
  src/volumes/shell_volume.cpp
  src/volumes/wavefront_volume.cpp
  src/volumes/harmonic_volume.cpp
  src/grid_lookup_simd.cpp
  src/inscatter.cpp
  src/beam_footprint.cpp
  src/coverage_accumulation.cpp
  src/beam_inscatter.cpp
  src/light_domain.cpp
  src/brick_volume.cpp
  src/wavefront_splat.cpp
  src/wavefront_rays.cpp
  src/wavefront_lookup.cpp
  src/wavefront_blend.cpp
  src/footprint_bands.cpp
  src/wavefront_light_map.cpp
  src/wavefront_mesh_light_map.cpp
  src/wavefront_point_index.cpp
  src/wavefront_sheet_build.cpp
  src/wavefront_tree_bounds.cpp
  src/wavefront_compact.cpp
  src/c_api.cpp)

# caustica/version.h: the package version (project() in the top CMakeLists.txt, the one source).
configure_file(include/caustica/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/caustica/version.h @ONLY)
set(runtime_includes $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                     $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# The static library: the C and the C++ API. Everything in this build links it.
add_library(caustica_runtime STATIC ${CAUSTICA_RUNTIME_SOURCES})
set_target_properties(caustica_runtime PROPERTIES EXPORT_NAME runtime)
target_include_directories(caustica_runtime PUBLIC ${runtime_includes} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(caustica_runtime PUBLIC caustica_formats glm::glm)
caustica_strict_warnings(caustica_runtime)

# With -DBUILD_SHARED_LIBS=ON, what is installed is a shared library instead, formats inside,
# whose only exported symbols are the C API's (caustica_runtime.h): a C ABI is the one that stays
# stable across compilers and standard libraries. Hidden visibility keeps the C++ internals out of
# the dynamic symbol table, and a version script also hides the standard library's template
# instantiations (libstdc++ marks namespace std visibility("default")).
if(BUILD_SHARED_LIBS)
  add_library(caustica_runtime_shared SHARED ${CAUSTICA_RUNTIME_SOURCES} ${CAUSTICA_FORMATS_SOURCES})
  set_target_properties(caustica_runtime_shared PROPERTIES
    EXPORT_NAME runtime OUTPUT_NAME caustica_runtime
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_compile_definitions(caustica_runtime_shared PRIVATE CAUSTICA_BUILDING_SHARED PUBLIC CAUSTICA_SHARED)
  target_include_directories(caustica_runtime_shared PUBLIC ${runtime_includes}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/formats/include> PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(caustica_runtime_shared PUBLIC glm::glm PRIVATE zstd::libzstd_shared)
  target_compile_features(caustica_runtime_shared PUBLIC cxx_std_17)
  if(NOT MSVC AND NOT APPLE)
    target_link_options(caustica_runtime_shared PRIVATE
      -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/caustica_runtime.map -Wl,--no-undefined)
    set_target_properties(caustica_runtime_shared PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/caustica_runtime.map)
  endif()
  caustica_strict_warnings(caustica_runtime_shared)
  set(installed_runtime caustica_runtime_shared)
else()
  set(installed_runtime caustica_runtime caustica_formats)
endif()

# --- Install: headers, the library, the shader includes, and a CMake package ---------------
# find_package(caustica 0.1 REQUIRED) then target_link_libraries(game PRIVATE caustica::runtime).
include(CMakePackageConfigHelpers)
install(TARGETS ${installed_runtime} EXPORT caustica-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The public headers only: the C and C++ APIs (caustica_runtime.h, caustica/runtime.h), what an
# engine splats a wavefront frame's beams and integrates beams in a medium with
# (wavefront_splat.h, beam_inscatter.h), and what those include. The rest (the writer, the
# lookup's internals) stays in the tree; package_test.sh checks that nothing else is installed
# and that each header compiles alone against the installed tree.
set(CAUSTICA_PUBLIC_RUNTIME_HEADERS
  caustica_runtime.h caustica/runtime.h caustica/wavefront_splat.h caustica/beam_inscatter.h
  caustica/beam_footprint.h caustica/constants.h caustica/geodesic_sphere.h caustica/medium.h caustica/octahedral.h
  caustica/pinhole_camera.h caustica/ray_grid.h caustica/receiver_plane.h caustica/wavefront_lookup.h caustica/wavefront_rays.h
  caustica/wavefront_light_map.h caustica/wavefront_point_index.h
  caustica/footprint_bands.h caustica/wavefront_mesh_light_map.h)
set(CAUSTICA_PUBLIC_FORMAT_HEADERS asset.h byte_io.h cell_encoding.h wavefront_layout.h)
foreach(h ${CAUSTICA_PUBLIC_RUNTIME_HEADERS})
  get_filename_component(dir ${h} DIRECTORY)
  install(FILES include/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir})
endforeach()
foreach(h ${CAUSTICA_PUBLIC_FORMAT_HEADERS})
  install(FILES ${PROJECT_SOURCE_DIR}/formats/include/caustica/format/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/caustica/format)
endforeach()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/caustica/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/caustica)
install(DIRECTORY shaders/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/caustica/shaders
  FILES_MATCHING PATTERN "*.glsl" PATTERN "*.hlsl" PATTERN "*.inc")
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/caustica)
install(EXPORT caustica-targets NAMESPACE caustica:: DESTINATION ${config_dir})
configure_package_config_file(caustica-config.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/caustica-config.cmake
  INSTALL_DESTINATION ${config_dir} PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
# 0.x: a minor version may change the API, so 0.1 accepts 0.1.z only (SameMinorVersion).
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/caustica-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/caustica-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/caustica-config-version.cmake
  DESTINATION ${config_dir})
