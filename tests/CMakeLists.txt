include(GoogleTest)

function(caustica_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json caustica_baker caustica_runtime caustica_formats GTest::gtest_main TBB::tbb)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    CAUSTICA_CLI="$<TARGET_FILE:caustica>"
    CAUSTICA_SAMPLES="${PROJECT_SOURCE_DIR}/samples"
    CAUSTICA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(props TIMEOUT 600)
  if(CAUSTICA_TEST_ENV)
    list(APPEND props ENVIRONMENT "${CAUSTICA_TEST_ENV}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()

# The GPU checks' harness (tests/gpu/): shaders that run one piece of a GPU path on given inputs,
# compiled by glslc with the live shaders' flags, on live/src's device and buffer passes.
find_package(Vulkan REQUIRED)
set(harness_spirv)
foreach(shader bricks events frame_layout)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/gpu/${shader}.spv.inc)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/gpu
    COMMAND ${GLSLC} --target-env=vulkan1.2 ${CAUSTICA_GLSLC_FLAGS} ${CMAKE_CURRENT_SOURCE_DIR}/gpu/${shader}.comp -o ${out}
    DEPENDS gpu/${shader}.comp ${CAUSTICA_SHADER_INCLUDES}
    COMMENT "glslc tests/gpu/${shader}.comp")
  list(APPEND harness_spirv ${out})
endforeach()
set(out ${CMAKE_CURRENT_BINARY_DIR}/gpu/frame_layout_hlsl.spv.inc)
add_custom_command(OUTPUT ${out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/gpu
  COMMAND ${GLSLC} -x hlsl -fshader-stage=compute --target-env=vulkan1.0 ${CAUSTICA_GLSLC_FLAGS}
          ${CMAKE_CURRENT_SOURCE_DIR}/gpu/frame_layout.hlsl -o ${out}
  DEPENDS gpu/frame_layout.hlsl ${CAUSTICA_SHADER_INCLUDES}
  COMMENT "glslc -x hlsl tests/gpu/frame_layout.hlsl")
list(APPEND harness_spirv ${out})
add_custom_target(caustica_harness_shaders DEPENDS ${harness_spirv})
add_library(caustica_gpu_harness STATIC gpu/gpu_harness.cpp)
add_dependencies(caustica_gpu_harness caustica_harness_shaders)
target_include_directories(caustica_gpu_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/gpu
  PRIVATE ${PROJECT_SOURCE_DIR}/live/src ${CMAKE_CURRENT_BINARY_DIR}/gpu)
set_source_files_properties(gpu/gpu_harness.cpp PROPERTIES COMPILE_OPTIONS -Wno-missing-field-initializers)
target_link_libraries(caustica_gpu_harness PUBLIC caustica_baker caustica_runtime glm::glm PRIVATE Vulkan::Vulkan)

caustica_test(test_geodesic test_geodesic.cpp)
caustica_test(test_optics test_optics.cpp)
caustica_test(test_scene_preview test_scene_preview.cpp)
caustica_test(test_asset_format test_asset_format.cpp)
caustica_test(test_scene test_scene.cpp)
caustica_test(test_ball_lens test_ball_lens.cpp)
caustica_test(test_energy test_energy.cpp)
caustica_test(test_determinism test_determinism.cpp)
caustica_test(test_cli test_cli.cpp)
add_dependencies(test_cli caustica)
caustica_test(test_shards test_shards.cpp)
add_dependencies(test_shards caustica)
caustica_test(test_mesh_loader test_mesh_loader.cpp)
caustica_test(test_gltf_scene test_gltf_scene.cpp)
caustica_test(test_gltf_bake test_gltf_bake.cpp)
caustica_test(test_harmonics test_harmonics.cpp)
add_dependencies(test_gltf_bake caustica)
caustica_test(test_runtime test_runtime.cpp)
caustica_test(test_lookup_batch test_lookup_batch.cpp)

# The C interface, compiled as C99 against caustica_runtime.h alone, on an asset baked by the CLI.
add_executable(test_c_api test_c_api.c)
set_target_properties(test_c_api PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON LINKER_LANGUAGE CXX)
target_link_libraries(test_c_api PRIVATE caustica_runtime m)
add_test(NAME c_api.bake_fixture
  COMMAND caustica bake ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_sphere.json -o ${CMAKE_CURRENT_BINARY_DIR}/tiny_sphere.caustic --quiet)
set_tests_properties(c_api.bake_fixture PROPERTIES FIXTURES_SETUP tiny_asset)
add_test(NAME c_api.runtime COMMAND test_c_api ${CMAKE_CURRENT_BINARY_DIR}/tiny_sphere.caustic)
set_tests_properties(c_api.runtime PROPERTIES FIXTURES_REQUIRED tiny_asset)
# The same checks on a wavefront asset (rays and their tree instead of cells).
add_test(NAME c_api.bake_wavefront_fixture
  COMMAND caustica bake ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_wavefront.json -o ${CMAKE_CURRENT_BINARY_DIR}/tiny_wavefront.caustic --quiet)
set_tests_properties(c_api.bake_wavefront_fixture PROPERTIES FIXTURES_SETUP tiny_wavefront)
add_test(NAME c_api.runtime_wavefront COMMAND test_c_api ${CMAKE_CURRENT_BINARY_DIR}/tiny_wavefront.caustic)
set_tests_properties(c_api.runtime_wavefront PROPERTIES FIXTURES_REQUIRED tiny_wavefront)
# ... and on a compact one (encoding 4: decoded on first use; its payloads handed out decoded).
add_test(NAME c_api.bake_compact_fixture
  COMMAND caustica bake ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_compact.json -o ${CMAKE_CURRENT_BINARY_DIR}/tiny_compact.caustic --quiet)
set_tests_properties(c_api.bake_compact_fixture PROPERTIES FIXTURES_SETUP tiny_compact)
add_test(NAME c_api.runtime_compact COMMAND test_c_api ${CMAKE_CURRENT_BINARY_DIR}/tiny_compact.caustic)
set_tests_properties(c_api.runtime_compact PROPERTIES FIXTURES_REQUIRED tiny_compact)
# The runtime's thread-safety under contention, on an asset of every kind (concurrency/): the grid
# and wavefront assets above, and a shells, a vdb and a spherical-harmonic one. `./run.sh test --tsan` runs the same
# program under ThreadSanitizer.
add_subdirectory(concurrency)
foreach(kind shells vdb sh)
  add_test(NAME concurrency.bake_${kind}_fixture
    COMMAND caustica bake ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_${kind}.json -o ${CMAKE_CURRENT_BINARY_DIR}/tiny_${kind}.caustic --quiet)
  set_tests_properties(concurrency.bake_${kind}_fixture PROPERTIES FIXTURES_SETUP tiny_${kind})
endforeach()
add_test(NAME Concurrency.RuntimeStress
  COMMAND runtime_stress ${CMAKE_CURRENT_BINARY_DIR}/tiny_sphere.caustic ${CMAKE_CURRENT_BINARY_DIR}/tiny_vdb.caustic
          ${CMAKE_CURRENT_BINARY_DIR}/tiny_shells.caustic ${CMAKE_CURRENT_BINARY_DIR}/tiny_wavefront.caustic
          ${CMAKE_CURRENT_BINARY_DIR}/tiny_compact.caustic ${CMAKE_CURRENT_BINARY_DIR}/tiny_sh.caustic)
set_tests_properties(Concurrency.RuntimeStress PROPERTIES FIXTURES_REQUIRED "tiny_asset;tiny_wavefront;tiny_shells;tiny_vdb;tiny_compact;tiny_sh")
caustica_test(test_characteristic test_characteristic.cpp)
target_link_libraries(test_characteristic PRIVATE caustica_live)
if(CAUSTICA_SANITIZE)
  # Mesa's lavapipe and its LLVM JIT keep allocations until exit and are unloaded at
  # vkDestroyInstance, so their leak reports cannot even be symbolised or suppressed. The live
  # tests keep AddressSanitizer and UBSan without the leak check; every other test keeps it.
  set(CAUSTICA_TEST_ENV "ASAN_OPTIONS=detect_leaks=0")
endif()
caustica_test(test_live test_live.cpp)
caustica_test(test_sparse test_sparse.cpp)
caustica_test(test_stability test_stability.cpp)
unset(CAUSTICA_TEST_ENV)
target_link_libraries(test_stability PRIVATE caustica_live)
target_link_libraries(test_sparse PRIVATE caustica_live caustica_gpu_harness)
target_link_libraries(test_live PRIVATE caustica_live caustica_gpu_harness)
caustica_test(test_curvature test_curvature.cpp)
caustica_test(test_wavefront_tree test_wavefront_tree.cpp)
caustica_test(test_wavefront_bake test_wavefront_bake.cpp)
caustica_test(test_wavefront_compact test_wavefront_compact.cpp)
add_dependencies(test_wavefront_compact caustica)
target_link_libraries(test_curvature PRIVATE caustica_live)
caustica_test(test_symmetry test_symmetry.cpp)
# These run lavapipe (in process, or in the tools they start): under the sanitizers without the
# leak check, as the live tests above (its LLVM JIT is unloaded before its leaks can be symbolised).
if(CAUSTICA_SANITIZE)
  set(CAUSTICA_TEST_ENV "ASAN_OPTIONS=detect_leaks=0")
endif()
caustica_test(test_free_form test_free_form.cpp)
target_link_libraries(test_free_form PRIVATE caustica_live)
# The runtime's private lanes header (runtime/src/float_lanes.h), both of its forms.
caustica_test(test_float_lanes test_float_lanes.cpp)
target_include_directories(test_float_lanes PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
caustica_test(test_inscatter test_inscatter.cpp)
target_link_libraries(test_inscatter PRIVATE caustica_live)
add_dependencies(test_inscatter caustica)
caustica_test(test_point_light test_point_light.cpp)
add_dependencies(test_point_light caustica)
caustica_test(test_gpu_lookup test_gpu_lookup.cpp)
target_link_libraries(test_gpu_lookup PRIVATE caustica_live caustica_gpu_harness)
unset(CAUSTICA_TEST_ENV)
caustica_test(test_wavefront test_wavefront.cpp)
caustica_test(test_mesh_light_map test_mesh_light_map.cpp)
add_dependencies(test_wavefront caustica)
caustica_test(test_export test_export.cpp)
target_link_libraries(test_export PRIVATE OpenVDB::openvdb)
add_dependencies(test_export caustica)

# The runtime and formats stay portable (portability_check.cmake says what it checks).
add_test(NAME portability.runtime_and_formats
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/portability_check.cmake)

# ... and with Clang as well as GCC, every public header alone too (portability_compilers.sh).
add_test(NAME portability.compilers
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/portability_compilers.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/portability)
set_tests_properties(portability.compilers PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# The installed package, static and shared, consumed by an outside C and C++ project
# (tests/package/package_test.sh says what it checks).
add_test(NAME package.install
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/package_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package
          ${CMAKE_CURRENT_BINARY_DIR}/tiny_sphere.caustic $<TARGET_FILE:caustica>)
set_tests_properties(package.install PROPERTIES FIXTURES_REQUIRED tiny_asset TIMEOUT 900)

# The real-time viewer, headless under Xvfb, against `caustica view` (lavapipe: no leak check).
if(TARGET caustica-viewer)
  if(CAUSTICA_SANITIZE)
    set(CAUSTICA_TEST_ENV "ASAN_OPTIONS=detect_leaks=0")
  endif()
  caustica_test(test_viewer test_viewer.cpp)
  unset(CAUSTICA_TEST_ENV)
  target_link_libraries(test_viewer PRIVATE OpenImageIO::OpenImageIO)
  target_compile_definitions(test_viewer PRIVATE CAUSTICA_VIEWER="$<TARGET_FILE:caustica-viewer>")
  add_dependencies(test_viewer caustica caustica-viewer)
endif()

# The Slurm deployment for real (deploy/slurm/cluster_test.sh): a single-node cluster started on
# this machine bakes a sample scene in 4 shards; skipped (77) without Slurm, munge or root.
add_test(NAME Cluster.SlurmShardsEqualTheLocalBake
         COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/slurm/cluster_test.sh $<TARGET_FILE:caustica>)
set_tests_properties(Cluster.SlurmShardsEqualTheLocalBake PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)

# Every ./run.sh mode works on a fresh machine, briefly: a few seconds of fuzzing (the clang
# build of the fuzz targets; the corpus and tests/regression untouched) and the benchmark sweep
# on the ball alone (bench/sweep.sh --smoke: every section and plot, one point each). `test`,
# `build`, `cluster-test` and `viewer` are the suite itself, Cluster.* and test_viewer; `demo`
# runs the commands the tests above run, on larger scenes.
add_test(NAME run_sh.fuzz_smoke COMMAND env CAUSTICA_FUZZ_SMOKE=1 ${PROJECT_SOURCE_DIR}/run.sh fuzz 3)
add_test(NAME run_sh.bench_smoke COMMAND env CAUSTICA_BUILD_DIR=${CMAKE_BINARY_DIR} bash ${PROJECT_SOURCE_DIR}/bench/sweep.sh --smoke)
set_tests_properties(run_sh.fuzz_smoke run_sh.bench_smoke PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
