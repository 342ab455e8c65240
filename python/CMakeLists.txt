# `import caustica` (pybind11, Debian's pybind11-dev): the runtime, the brute-force reference and
# the compare metrics for Python, built into
# ${CMAKE_BINARY_DIR}/python (PYTHONPATH=build/python) and installed into the prefix's
# lib/python3/dist-packages. Its tests (pytest) run the CLI beside it.
#
# Debian's Python: /usr/bin/python3 where it exists (its numpy and pytest are what run.sh installs;
# a python3 earlier in PATH, such as a pyenv one, would build a module numpy is missing from).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

# (NO_EXTRAS: no link-time optimisation, a serial link step on two cores for nothing measured)
pybind11_add_module(caustica_python MODULE NO_EXTRAS caustica_module.cpp ${PROJECT_SOURCE_DIR}/tools/image_metrics.cpp)
target_include_directories(caustica_python PRIVATE ${PROJECT_SOURCE_DIR}/tools)
set_target_properties(caustica_python PROPERTIES OUTPUT_NAME caustica LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(caustica_python PRIVATE caustica_baker caustica_runtime nlohmann_json::nlohmann_json)
# Where Debian's python3 looks (not ${CMAKE_INSTALL_LIBDIR}: with the prefix /usr that is the
# multiarch lib/x86_64-linux-gnu, which no interpreter searches).
install(TARGETS caustica_python LIBRARY DESTINATION lib/python3/dist-packages)

if(CAUSTICA_BUILD_TESTS)
  add_test(NAME python.module COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CAUSTICA_CLI=$<TARGET_FILE:caustica>;CAUSTICA_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data;CAUSTICA_TEST_OUT=${CMAKE_BINARY_DIR}/tests/python")
endif()
