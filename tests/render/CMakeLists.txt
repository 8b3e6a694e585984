softplan_add_test(render_tests
  SOURCES
    colormap_test.cpp
    camera_test.cpp
    png_test.cpp
    renderer_test.cpp
  LIBS softplan_render)
