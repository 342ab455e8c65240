# Fuzz targets (libFuzzer): the asset reader (and the runtime on what it accepts), the scene
# parser and the glTF scene reader. `./run.sh fuzz [seconds]` builds them with clang, -fsanitize=fuzzer,address,undefined,
# in build-fuzz/. Every build replays, as ctest tests, the corpus tests/fuzz_corpus/<target>/
# (seeds and the inputs that added coverage) and the crash inputs tests/regression/<target>/
# (each renamed fixed-*.* once fixed), so that a crash found once stays fixed.
if(CAUSTICA_FUZZ)
  foreach(target asset_reader scene_parser gltf_scene)
    add_executable(fuzz_${target} ${target}_fuzz.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  target_link_libraries(fuzz_asset_reader PRIVATE caustica_runtime)
  # The parser alone, without the baker's Embree and OpenVDB.
  target_sources(fuzz_scene_parser PRIVATE ${PROJECT_SOURCE_DIR}/baker/src/scene_parser.cpp ${PROJECT_SOURCE_DIR}/baker/src/gltf_scene.cpp)
  target_include_directories(fuzz_scene_parser PRIVATE ${PROJECT_SOURCE_DIR}/baker/include ${PROJECT_SOURCE_DIR}/runtime/include)
  target_link_libraries(fuzz_scene_parser PRIVATE caustica_formats glm::glm nlohmann_json::nlohmann_json)
  target_sources(fuzz_gltf_scene PRIVATE ${PROJECT_SOURCE_DIR}/baker/src/gltf_scene.cpp)
  target_include_directories(fuzz_gltf_scene PRIVATE ${PROJECT_SOURCE_DIR}/baker/include ${PROJECT_SOURCE_DIR}/runtime/include)
  target_link_libraries(fuzz_gltf_scene PRIVATE caustica_formats glm::glm nlohmann_json::nlohmann_json)
else()
  foreach(target asset_reader scene_parser gltf_scene)
    add_executable(fuzz_${target}_replay ${target}_fuzz.cpp replay_main.cpp)
    add_test(NAME fuzz_corpus.${target} COMMAND fuzz_${target}_replay ${PROJECT_SOURCE_DIR}/tests/fuzz_corpus/${target})
    file(GLOB crashes ${PROJECT_SOURCE_DIR}/tests/regression/${target}/*)
    if(crashes)
      add_test(NAME fuzz_regression.${target} COMMAND fuzz_${target}_replay ${PROJECT_SOURCE_DIR}/tests/regression/${target})
    endif()
  endforeach()
  target_link_libraries(fuzz_asset_reader_replay PRIVATE caustica_runtime)
  target_link_libraries(fuzz_scene_parser_replay PRIVATE caustica_baker)
  target_link_libraries(fuzz_gltf_scene_replay PRIVATE caustica_baker)
endif()
