add_library(softplan_scene STATIC
  obstacle_field.cpp
  scene_loader.cpp
)
target_link_libraries(softplan_scene PUBLIC softplan_geometry PRIVATE softplan_warnings yaml-cpp)
