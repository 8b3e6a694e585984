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
