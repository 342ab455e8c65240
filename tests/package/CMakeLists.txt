# A game's own project, outside Caustica's tree, consuming the installed package exactly as the
# README's "Integrating the runtime" says (tests/package/package_test.sh builds and runs it).
cmake_minimum_required(VERSION 3.16)
project(caustica_consumer LANGUAGES C CXX)

set(CAUSTICA_WANT 0.1 CACHE STRING "the version asked of find_package")
find_package(caustica ${CAUSTICA_WANT} REQUIRED)

# C: the C99 API.
add_executable(consumer_c consumer.c)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(consumer_c PRIVATE caustica::runtime)

# C++ calling the C API (what a shared library offers: caustica_SHARED exports the C API only).
add_executable(consumer_c_from_cpp consumer.c)
set_source_files_properties(consumer.c TARGET_DIRECTORY consumer_c_from_cpp PROPERTIES LANGUAGE CXX)
target_link_libraries(consumer_c_from_cpp PRIVATE caustica::runtime)

# C++: the C++ API, from the static library.
if(NOT caustica_SHARED)
  add_executable(consumer_cpp consumer.cpp)
  target_link_libraries(consumer_cpp PRIVATE caustica::runtime)
endif()

# The shader includes are installed where the package says.
if(NOT EXISTS ${caustica_SHADER_DIR}/caustica_bricks.glsl)
  message(FATAL_ERROR "caustica_SHADER_DIR (${caustica_SHADER_DIR}) has no caustica_bricks.glsl")
endif()
