# scene: the in-memory scene, its strict YAML loader and the ObstacleField query structure.
add_library(softplan_scene STATIC
  obstacle_field.cpp
  obstacle_motion.cpp
  goal_region.cpp
  moving_obstacles.cpp
  scene_loader.cpp
  scene_reading.cpp
  read_world.cpp
  read_obstacles.cpp
  read_obstacle_motion.cpp
  read_task.cpp
  read_body.cpp
  read_solid_body.cpp
  read_soft_obstacles.cpp
  soft_obstacle_placement.cpp
  rest_overlap.cpp
  read_planner.cpp
  read_follower.cpp
  read_simulation.cpp
  read_constraints.cpp
  read_render.cpp
  check_placement.cpp
  scene_overrides.cpp
  yaml_reader.cpp
  did_you_mean.cpp
)
target_link_libraries(softplan_scene PUBLIC softplan_geometry PRIVATE softplan_warnings yaml-cpp)
target_include_directories(softplan_scene PRIVATE ${PROJECT_SOURCE_DIR}/src)
