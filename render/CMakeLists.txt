# render: the headless renderer (OSMesa or surfaceless EGL behind GlContext), PNG output, the frame log and the
# asynchronous frame recorder. Depends on scene and geometry only (docs/rendering.md).
add_library(softplan_render STATIC
  src/annotation.cpp
  src/camera.cpp
  src/colormap.cpp
  src/frame_log.cpp
  src/frame_recorder.cpp
  src/gl_api.cpp
  src/gltf_export.cpp
  src/gl_context.cpp
  src/gl_backends.cpp
  src/osmesa_context.cpp
  src/egl_context.cpp
  src/image.cpp
  src/renderer.cpp
  src/scene_geometry.cpp
  src/video.cpp
  src/vtk_export.cpp
)
target_include_directories(softplan_render
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(softplan_render
  PUBLIC softplan_scene softplan_geometry
  PRIVATE softplan_warnings PkgConfig::EGL PkgConfig::FREETYPE TinyGLTF::TinyGLTF PNG::PNG Threads::Threads ${CMAKE_DL_LIBS})
# GL is called only through the table of gl_api.hpp, filled by the context's own proc-address
# lookup; libOSMesa is loaded with dlopen. The prototypes give the table's types.
target_compile_definitions(softplan_render PRIVATE GL_GLEXT_PROTOTYPES)
