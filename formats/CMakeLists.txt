# formats: the asset container. Standard library and zstd (compact wavefront payloads) only:
# engines link it through the runtime.
set(CAUSTICA_FORMATS_SOURCES
  src/crc32.cpp
  src/byte_io.cpp
  src/asset_reader.cpp
  src/asset_writer.cpp
  src/brick_layout.cpp
  src/file_io.cpp
  src/wavefront_layout.cpp
  src/wavefront_compact.cpp
  src/payloads/payload_registry.cpp
  src/payloads/dense_payload.cpp
  src/payloads/grid_payload.cpp
  src/payloads/shell_payload.cpp
  src/payloads/sparse_payload.cpp
  src/payloads/wavefront_payload.cpp)
list(TRANSFORM CAUSTICA_FORMATS_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(CAUSTICA_FORMATS_SOURCES ${CAUSTICA_FORMATS_SOURCES} PARENT_SCOPE)  # the shared runtime compiles them too

add_library(caustica_formats STATIC ${CAUSTICA_FORMATS_SOURCES})
set_target_properties(caustica_formats PROPERTIES EXPORT_NAME formats)
target_include_directories(caustica_formats PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(caustica_formats PUBLIC cxx_std_17)
target_link_libraries(caustica_formats PUBLIC zstd::libzstd_shared)
caustica_strict_warnings(caustica_formats)
