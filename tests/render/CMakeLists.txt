softplan_add_test(render_tests
  SOURCES
    colormap_test.cpp
    camera_test.cpp
    camera_check_test.cpp
    frame_log_test.cpp
    frame_log_input_test.cpp
    frame_recorder_test.cpp
    png_test.cpp
    renderer_test.cpp
    scene_geometry_test.cpp
    video_test.cpp
    gl_backend_test.cpp
    annotation_test.cpp
    gltf_moving_test.cpp
    gltf_export_test.cpp
    soft_obstacles_test.cpp
  LIBS softplan_render TinyGLTF::TinyGLTF)
# The renderer's GL-free internals (scene_geometry.hpp) are tested directly.
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/src)

# The CLI end to end (needs the softplan binary built first).
softplan_add_test(render_cli_tests
  SOURCES render_cli_test.cpp
  LIBS softplan_render)
add_dependencies(render_cli_tests softplan)
