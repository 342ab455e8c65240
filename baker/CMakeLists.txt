# baker: photon tracing (Embree 3, TBB) and the volume builders. Embree is included by
# src/caster_scene.cpp alone, OpenVDB by src/vdb_deposit.cpp alone.
add_library(caustica_baker STATIC
  src/scene_parser.cpp
  src/mesh_loader.cpp
  src/caster_geometry.cpp
  src/caster_scene.cpp
  src/grid_deposit.cpp
  src/shell_deposit.cpp
  src/baker.cpp
  src/receiver_reference.cpp
  src/obj_reader.cpp
  src/symmetry.cpp
  src/vdb_deposit.cpp)
target_include_directories(caustica_baker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(caustica_baker
  PUBLIC caustica_runtime caustica_formats glm::glm TBB::tbb
  PRIVATE embree nlohmann_json::nlohmann_json assimp::assimp OpenVDB::openvdb)
# Lets llrint and sqrt compile to single instructions on the deposit path (no errno).
target_compile_options(caustica_baker PRIVATE -fno-math-errno)
