# baker: photon tracing (Embree 3, TBB) and the volume builders. Embree is included by
# src/caster_scene.cpp alone, OpenVDB by src/vdb_deposit.cpp alone, assimp by src/mesh_import.cpp.
add_library(caustica_baker STATIC
  src/scene_parser.cpp
  src/gltf_scene.cpp
  src/mesh_import.cpp
  src/isolated_import.cpp
  src/mesh_topology.cpp
  src/shading_normals.cpp
  src/caster_geometry.cpp
  src/free_form.cpp
  src/caster_scene.cpp
  src/caster.cpp
  src/exit_rays.cpp
  src/pilot.cpp
  src/volume_builder.cpp
  src/wavefront_sampler.cpp
  src/grid_deposit.cpp
  src/shell_deposit.cpp
  src/vdb_deposit.cpp
  src/bake_plan.cpp
  src/sample_baker.cpp
  src/photon_sample_baker.cpp
  src/wavefront_sample_baker.cpp
  src/bake_benchmarks.cpp
  src/baker.cpp
  src/harmonic_fit.cpp
  src/harmonic_bake.cpp
  src/adaptive_lights.cpp
  src/receiver_reference.cpp
  src/inscatter_reference.cpp
  src/segment_splat.cpp
  src/shard_merge.cpp
  src/obj_reader.cpp
  src/symmetry.cpp
  src/scene_preview.cpp)
target_include_directories(caustica_baker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(caustica_baker
  PUBLIC caustica_runtime caustica_formats glm::glm TBB::tbb
  PRIVATE embree nlohmann_json::nlohmann_json assimp::assimp OpenVDB::openvdb)
# Lets llrint and sqrt compile to single instructions on the deposit path (no errno).
target_compile_options(caustica_baker PRIVATE -fno-math-errno)
# Where this build puts the importer, for hosts that link the library from the build tree.
target_compile_definitions(caustica_baker PRIVATE
  CAUSTICA_IMPORTER_BUILD_PATH="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/caustica-import")

# The mesh importer process (mesh_import.h): assimp in a process of its own, with limits. Lean (the
# import and assimp, none of Embree, TBB or OpenVDB: it starts fast), and never sanitized: its
# address-space limit is what stops a runaway import, and AddressSanitizer's shadow memory alone
# would exceed any such limit. The import code it runs is tested sanitized in-process.
add_executable(caustica-import importer/caustica_import.cpp src/mesh_import.cpp)
target_include_directories(caustica-import PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/runtime/include
  ${PROJECT_SOURCE_DIR}/formats/include)
target_link_libraries(caustica-import PRIVATE assimp::assimp glm::glm)
if(CAUSTICA_SANITIZE)
  target_compile_options(caustica-import PRIVATE -fno-sanitize=all)
  target_link_options(caustica-import PRIVATE -fno-sanitize=all)
endif()
add_dependencies(caustica_baker caustica-import)
