# render: the headless renderer (OSMesa behind GlContext), PNG output, the frame log and the
# asynchronous frame recorder. Depends on scene and geometry only (docs/rendering.md).
add_library(softplan_render STATIC
  src/camera.cpp
  src/colormap.cpp
  src/frame_log.cpp
  src/frame_recorder.cpp
  src/osmesa_context.cpp
  src/png_io.cpp
  src/renderer.cpp
  src/scene_geometry.cpp
  src/video.cpp
)
target_include_directories(softplan_render
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(softplan_render
  PUBLIC softplan_scene softplan_geometry
  PRIVATE softplan_warnings PkgConfig::OSMESA PNG::PNG Threads::Threads)
# libOSMesa exports the GL 3.3 core entry points itself; never link libGL next to it.
target_compile_definitions(softplan_render PRIVATE GL_GLEXT_PROTOTYPES)
