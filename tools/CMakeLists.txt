add_executable(caustica
  main.cpp
  progress_bar.cpp
  cmd_bake.cpp
  cmd_info.cpp
  cmd_bench_trace.cpp)
target_link_libraries(caustica PRIVATE caustica_baker caustica_runtime caustica_formats
  CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json TBB::tbb)
