# prehensile_render: grasp scenes drawn with OpenGL 3.3 core, headless through OSMesa.
# No Qt: every GL function comes through a get-proc-address callback, so the workbench's view
# draws with the same GlSceneRenderer, given QOpenGLContext::getProcAddress.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)

# Shaders are compiled into the library (no data files needed at run time). The generated
# file is rewritten only when a shader changes.
set(PREHENSILE_SHADER_DIR "${PROJECT_SOURCE_DIR}/resources/shaders")
file(GLOB PREHENSILE_SHADERS CONFIGURE_DEPENDS
     "${PREHENSILE_SHADER_DIR}/*.vert" "${PREHENSILE_SHADER_DIR}/*.frag")
set(PREHENSILE_EMBEDDED_SHADERS "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.cpp")
add_custom_command(
  OUTPUT "${PREHENSILE_EMBEDDED_SHADERS}"
  COMMAND "${CMAKE_COMMAND}" "-DSHADER_DIR=${PREHENSILE_SHADER_DIR}"
          "-DOUTPUT=${PREHENSILE_EMBEDDED_SHADERS}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake"
  DEPENDS ${PREHENSILE_SHADERS} "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake"
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(prehensile_render SHARED
  src/camera.cpp
  src/gl/gl_functions.cpp
  src/gl_scene_renderer.cpp
  src/image.cpp
  src/legend.cpp
  src/osmesa_renderer.cpp
  src/primitives.cpp
  src/raycast.cpp
  src/renderer.cpp
  src/scene.cpp
  src/scene_builder.cpp
  src/view_choice.cpp
  "${PREHENSILE_EMBEDDED_SHADERS}")
add_library(Prehensile::render ALIAS prehensile_render)
target_include_directories(prehensile_render
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(prehensile_render
  PUBLIC prehensile_core
  PRIVATE PkgConfig::OSMESA PNG::PNG)
set_target_properties(prehensile_render PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME render
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  DEFINE_SYMBOL ""
  LIBRARY_OUTPUT_DIRECTORY "${PREHENSILE_LIBRARY_BUILD_DIR}")
