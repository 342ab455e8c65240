# The runtime under contention (runtime_stress.cpp): built into the test suite, and by
# `./run.sh test --tsan` alone with the runtime under ThreadSanitizer (CAUSTICA_TSAN).
find_package(Threads REQUIRED)
add_executable(runtime_stress runtime_stress.cpp)
target_link_libraries(runtime_stress PRIVATE caustica_runtime Threads::Threads)
