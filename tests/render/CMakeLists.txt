softplan_add_test(render_tests
  SOURCES
    colormap_test.cpp
    camera_test.cpp
    frame_log_test.cpp
    frame_recorder_test.cpp
    png_test.cpp
    renderer_test.cpp
    video_test.cpp
  LIBS softplan_render)

# The CLI end to end (needs the softplan binary built first).
softplan_add_test(render_cli_tests
  SOURCES render_cli_test.cpp
  LIBS softplan_render)
add_dependencies(render_cli_tests softplan)
