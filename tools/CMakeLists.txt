

add_executable(caustica
  main.cpp
  progress_bar.cpp
  receiver_options.cpp
  inscatter_options.cpp
  scene_options.cpp
  cmd_inspect.cpp
  image_io.cpp
  image_metrics.cpp
  view_layers.cpp
  bake_settings.cpp
  cmd_bake.cpp
  cmd_merge.cpp
  cmd_bake_all.cpp
  asset_library.cpp
  task_pool.cpp
  text_file.cpp
  cmd_info.cpp
  cmd_lookup.cpp
  cmd_reference.cpp
  cmd_compare.cpp
  cmd_view.cpp
  cmd_live.cpp
  cmd_curvature.cpp
  cmd_export.cpp
  cmd_plot.cpp
  cmd_bench_trace.cpp
  cmd_bench_lookup.cpp
  cmd_bench_decode.cpp
  cmd_bench_inscatter.cpp)
target_compile_definitions(caustica PRIVATE CAUSTICA_VERSION="${PROJECT_VERSION}")
target_link_libraries(caustica PRIVATE caustica_live caustica_baker caustica_runtime caustica_formats
  CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json TBB::tbb OpenImageIO::OpenImageIO OpenVDB::openvdb)
