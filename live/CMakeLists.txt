# live: the ray characteristic equation each frame (paper 000), on the CPU and in Vulkan compute.
find_package(Vulkan REQUIRED)
find_program(GLSLC glslc REQUIRED)

# GLSL compute shaders -> SPIR-V words (glslc -mfmt=num), included by src/vulkan_live.cpp and src/vulkan_lookup.cpp
# (the tests' own shaders: tests/gpu/, compiled there with the same flags).
set(CAUSTICA_SHADERS trace intensity splat curvature beam_splat inscatter_beams lookup_grid)
set(CAUSTICA_HLSL_SHADERS lookup_grid)  # the runtime's HLSL include, tested
file(GLOB shader_includes ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.hlsl
     ${PROJECT_SOURCE_DIR}/runtime/shaders/*.glsl ${PROJECT_SOURCE_DIR}/runtime/shaders/*.hlsl
     ${PROJECT_SOURCE_DIR}/runtime/shaders/*.inc)
set(spirv_includes)
set(glslc_flags -O -mfmt=num -I ${CMAKE_CURRENT_SOURCE_DIR}/shaders -I ${PROJECT_SOURCE_DIR}/runtime/shaders)
set(CAUSTICA_GLSLC_FLAGS ${glslc_flags} PARENT_SCOPE)
set(CAUSTICA_SHADER_INCLUDES ${shader_includes} PARENT_SCOPE)
foreach(shader ${CAUSTICA_SHADERS})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/shaders/${shader}.spv.inc)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
    COMMAND ${GLSLC} --target-env=vulkan1.2 ${glslc_flags} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${shader}.comp -o ${out}
    DEPENDS shaders/${shader}.comp ${shader_includes}
    COMMENT "glslc ${shader}.comp")
  list(APPEND spirv_includes ${out})
endforeach()
# The rasterised passes' graphics stages: the light map's and the beams in a medium.
foreach(stage beam_raster.vert beam_raster.frag beam_cover.vert beam_cover.frag inscatter_raster.vert inscatter_raster.frag)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/shaders/${stage}.spv.inc)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
    COMMAND ${GLSLC} --target-env=vulkan1.2 ${glslc_flags} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${stage} -o ${out}
    DEPENDS shaders/${stage} ${shader_includes}
    COMMENT "glslc ${stage}")
  list(APPEND spirv_includes ${out})
endforeach()
# HLSL through glslang's HLSL front end, to SPIR-V 1.0 (its storage buffers are BufferBlocks).
foreach(shader ${CAUSTICA_HLSL_SHADERS})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/shaders/${shader}_hlsl.spv.inc)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
    COMMAND ${GLSLC} -x hlsl -fshader-stage=compute --target-env=vulkan1.0 ${glslc_flags}
            ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${shader}.hlsl -o ${out}
    DEPENDS shaders/${shader}.hlsl ${shader_includes}
    COMMENT "glslc -x hlsl ${shader}.hlsl")
  list(APPEND spirv_includes ${out})
endforeach()
# The payload kinds' lookups: one source per language, one binary per kind.
foreach(kind sparse shells wavefront)
  string(TOUPPER ${kind} KIND)
  set(glsl_out ${CMAKE_CURRENT_BINARY_DIR}/shaders/lookup_${kind}.spv.inc)
  set(hlsl_out ${CMAKE_CURRENT_BINARY_DIR}/shaders/lookup_${kind}_hlsl.spv.inc)
  add_custom_command(OUTPUT ${glsl_out} ${hlsl_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
    COMMAND ${GLSLC} --target-env=vulkan1.2 ${glslc_flags} -DCAUSTICA_${KIND} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/lookup_payloads.comp -o ${glsl_out}
    COMMAND ${GLSLC} -x hlsl -fshader-stage=compute --target-env=vulkan1.0 ${glslc_flags} -DCAUSTICA_${KIND}
            ${CMAKE_CURRENT_SOURCE_DIR}/shaders/lookup_payloads.hlsl -o ${hlsl_out}
    DEPENDS shaders/lookup_payloads.comp shaders/lookup_payloads.hlsl ${shader_includes}
    COMMENT "glslc lookup_payloads (${kind})")
  list(APPEND spirv_includes ${glsl_out} ${hlsl_out})
endforeach()
add_custom_target(caustica_shaders DEPENDS ${spirv_includes})

add_library(caustica_live STATIC
  src/cpu_tracer.cpp
  src/beam_pass.cpp
  src/splat.cpp
  src/gpu_bvh.cpp
  src/curvature.cpp
  src/vulkan_live.cpp
  src/vulkan_lookup.cpp
  src/raster_pass.cpp)
add_dependencies(caustica_live caustica_shaders)
target_include_directories(caustica_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/shaders)
# Vulkan structs are initialised as {sType} with the rest zero, on purpose.
set_source_files_properties(src/vulkan_live.cpp src/vulkan_lookup.cpp src/raster_pass.cpp PROPERTIES COMPILE_OPTIONS -Wno-missing-field-initializers)
target_link_libraries(caustica_live PUBLIC caustica_baker caustica_runtime glm::glm TBB::tbb PRIVATE Vulkan::Vulkan)
