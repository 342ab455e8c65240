cmake_minimum_required(VERSION 3.22)
project(caustica VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)
# The asset format version the runtime reads: asset.h's kFormatVersion, the one source.
file(STRINGS ${PROJECT_SOURCE_DIR}/formats/include/caustica/format/asset.h format_line REGEX "kFormatVersion = [0-9]+")
string(REGEX REPLACE ".*kFormatVersion = ([0-9]+).*" "\\1" CAUSTICA_FORMAT_VERSION "${format_line}")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(CAUSTICA_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(CAUSTICA_FUZZ "Build the libFuzzer targets only (clang; ./run.sh fuzz)" OFF)
if(CAUSTICA_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CAUSTICA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# ThreadSanitizer over the runtime (what promises lookups from any thread) and its stress test
# alone: `./run.sh test --tsan`. The baker, live mode and tools stay out (TBB and lavapipe are not
# instrumented, and promise nothing of the kind here).
option(CAUSTICA_TSAN "Build the runtime and tests/concurrency with ThreadSanitizer (needs every CAUSTICA_BUILD_* off)" OFF)
if(CAUSTICA_TSAN)
  if(CAUSTICA_SANITIZE)
    message(FATAL_ERROR "CAUSTICA_TSAN and CAUSTICA_SANITIZE are two builds: ThreadSanitizer cannot run beside AddressSanitizer")
  endif()
  if(CAUSTICA_BUILD_BAKER OR CAUSTICA_BUILD_TESTS)
    message(FATAL_ERROR "CAUSTICA_TSAN builds the runtime alone: set CAUSTICA_BUILD_BAKER, _LIVE, _TOOLS and _TESTS off")
  endif()
  add_compile_options(-fsanitize=thread -g -O1)
  add_link_options(-fsanitize=thread)
endif()

add_compile_options(-Wall -Wextra)

# What a game engine links (formats/, runtime/) compiles warning-free under the strictest warnings
# of each compiler family, as errors: MSVC's /W4 and GCC/Clang's conversion and shadowing checks.
function(caustica_strict_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4 /WX)
  else()
    target_compile_options(${target} PRIVATE -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion
                                             -Wold-style-cast -Werror)
  endif()
endfunction()

# --- What to build ---------------------------------------------------------------------
# A game engine needs the runtime alone: with every option off, the configure needs a C++17
# compiler and GLM, nothing else (tests/package/package_test.sh checks that no other package is
# even looked for). Each part needs the ones before it: live and the tools link the baker, the tools
# link live, and the tests run the tools.
option(CAUSTICA_BUILD_BAKER "The offline baker (Embree, TBB, OpenVDB, assimp, nlohmann_json)" ON)
option(CAUSTICA_BUILD_LIVE "The live mode (Vulkan, glslc); needs the baker" ON)
option(CAUSTICA_BUILD_TOOLS "The caustica command line and viewer (CLI11, spdlog, OpenImageIO, GLFW); need the baker and live" ON)
option(CAUSTICA_BUILD_TESTS "The tests (GoogleTest); need the tools" ON)
if(CAUSTICA_BUILD_LIVE AND NOT CAUSTICA_BUILD_BAKER)
  message(FATAL_ERROR "CAUSTICA_BUILD_LIVE needs CAUSTICA_BUILD_BAKER")
endif()
if(CAUSTICA_BUILD_TOOLS AND NOT (CAUSTICA_BUILD_BAKER AND CAUSTICA_BUILD_LIVE))
  message(FATAL_ERROR "CAUSTICA_BUILD_TOOLS needs CAUSTICA_BUILD_BAKER and CAUSTICA_BUILD_LIVE")
endif()
# The Python module (python/: pybind11-dev, Debian's python3 and numpy): with the tools, whose
# command line its tests compare it with; never in the runtime-alone configure, nor under a
# sanitizer (an instrumented extension needs an instrumented interpreter: the module's C++ is
# the runtime's and the baker's, which the sanitized tests cover).
include(CMakeDependentOption)
cmake_dependent_option(CAUSTICA_BUILD_PYTHON "The Python module, import caustica (pybind11)" ON
                       "CAUSTICA_BUILD_TOOLS;NOT CAUSTICA_FUZZ;NOT CAUSTICA_SANITIZE;NOT CAUSTICA_TSAN" OFF)
if(CAUSTICA_BUILD_TESTS AND NOT CAUSTICA_BUILD_TOOLS)
  message(FATAL_ERROR "CAUSTICA_BUILD_TESTS needs CAUSTICA_BUILD_TOOLS (the tests run the command line)")
endif()

# --- Dependencies (Debian 12 packages) -------------------------------------------------
find_package(glm REQUIRED)
find_package(zstd CONFIG REQUIRED)  # compact wavefront payloads (libzstd-dev); the runtime links it
if(CAUSTICA_BUILD_BAKER AND NOT CAUSTICA_FUZZ)
  find_package(TBB CONFIG REQUIRED)
  find_package(embree 3 REQUIRED)
  find_package(nlohmann_json REQUIRED)
  find_package(assimp REQUIRED)
  # OpenVDB (Debian 12): its FindOpenVDB.cmake wants TBB and OpenEXR found by their CONFIG files
  # first, and Boost iostreams installed (libboost-iostreams-dev, which the package does not pull).
  find_package(OpenEXR CONFIG REQUIRED)
  list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
  find_package(OpenVDB REQUIRED)
endif()
if(CAUSTICA_FUZZ)
  find_package(nlohmann_json REQUIRED)
endif()
if(CAUSTICA_BUILD_TOOLS AND NOT CAUSTICA_FUZZ)
  find_package(CLI11 REQUIRED)
  find_package(spdlog REQUIRED)
  find_package(OpenImageIO CONFIG REQUIRED)   # needs openimageio-tools: its targets name /usr/bin/iconvert
  find_package(glfw3 3.3)                     # the viewer's window (libglfw3-dev; run.sh installs it)
endif()
if(CAUSTICA_BUILD_TESTS AND NOT CAUSTICA_FUZZ)
  find_package(GTest REQUIRED)
endif()

enable_testing()

add_subdirectory(formats)
add_subdirectory(runtime)
if(CAUSTICA_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()
if(CAUSTICA_BUILD_BAKER)
  add_subdirectory(baker)
endif()
if(CAUSTICA_BUILD_LIVE)
  add_subdirectory(live)
endif()
if(CAUSTICA_BUILD_TOOLS)
  add_subdirectory(tools)
  if(glfw3_FOUND)
    add_subdirectory(samples/viewer)  # caustica-viewer
  else()
    message(WARNING "GLFW 3.3 not found (Debian: libglfw3-dev): caustica-viewer and its tests are not built")
  endif()
endif()
if(CAUSTICA_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(CAUSTICA_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
if(CAUSTICA_TSAN OR (CAUSTICA_SANITIZE AND NOT CAUSTICA_BUILD_TESTS))
  add_subdirectory(tests/concurrency)  # the runtime alone under a sanitizer: its stress test
endif()
