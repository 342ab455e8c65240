include(GoogleTest)

function(caustica_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json caustica_baker caustica_runtime caustica_formats GTest::gtest_main TBB::tbb)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    CAUSTICA_CLI="$<TARGET_FILE:caustica>"
    CAUSTICA_SAMPLES="${PROJECT_SOURCE_DIR}/samples")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

caustica_test(test_geodesic test_geodesic.cpp)
caustica_test(test_optics test_optics.cpp)
caustica_test(test_asset_format test_asset_format.cpp)
caustica_test(test_scene test_scene.cpp)
caustica_test(test_ball_lens test_ball_lens.cpp)
caustica_test(test_energy test_energy.cpp)
caustica_test(test_determinism test_determinism.cpp)
caustica_test(test_cli test_cli.cpp)
add_dependencies(test_cli caustica)
caustica_test(test_mesh_loader test_mesh_loader.cpp)
