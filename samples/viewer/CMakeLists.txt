# caustica-viewer: the runtime in a real-time Vulkan renderer (GLFW window and swapchain).
find_package(Vulkan REQUIRED)

set(viewer_spirv)
file(GLOB runtime_shader_sources ${PROJECT_SOURCE_DIR}/runtime/shaders/*)
function(viewer_shader source out)  # extra arguments: glslc flags
  set(path ${CMAKE_CURRENT_BINARY_DIR}/shaders/${out}.spv.inc)
  add_custom_command(OUTPUT ${path}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
    COMMAND ${GLSLC} --target-env=vulkan1.2 -O -mfmt=num ${ARGN} -I ${CMAKE_CURRENT_SOURCE_DIR}/shaders
            -I ${PROJECT_SOURCE_DIR}/runtime/shaders ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${source} -o ${path}
    DEPENDS shaders/${source} shaders/scene.glsl ${runtime_shader_sources}
    COMMENT "glslc ${out}")
  set(viewer_spirv ${viewer_spirv} ${path} PARENT_SCOPE)
endfunction()
viewer_shader(scene.vert scene.vert)
viewer_shader(shadow.vert shadow.vert)
viewer_shader(caster.frag caster.frag)
viewer_shader(receiver.frag receiver_grid.frag -DCAUSTICA_GRID)
viewer_shader(receiver.frag receiver_sparse.frag -DCAUSTICA_SPARSE)
viewer_shader(receiver.frag receiver_shells.frag -DCAUSTICA_SHELLS)
viewer_shader(receiver.frag receiver_wavefront.frag -DCAUSTICA_WAVEFRONT)
viewer_shader(receiver.frag receiver_light_maps.frag -DCAUSTICA_LIGHT_MAPS)
add_custom_target(caustica_viewer_shaders DEPENDS ${viewer_spirv})

add_executable(caustica-viewer main.cpp viewer_renderer.cpp)
add_dependencies(caustica-viewer caustica_viewer_shaders)
target_include_directories(caustica-viewer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/shaders)
target_link_libraries(caustica-viewer PRIVATE caustica_baker caustica_runtime glfw Vulkan::Vulkan CLI11::CLI11 OpenImageIO::OpenImageIO)
set_source_files_properties(viewer_renderer.cpp PROPERTIES COMPILE_OPTIONS -Wno-missing-field-initializers)
