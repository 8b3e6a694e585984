# The strict loader (shipped scenes, the bad-scene manifest bad/cases.txt) and the ObstacleField.
softplan_add_test(scene_tests SOURCES scene_loader_test.cpp scene_overrides_test.cpp obstacle_field_test.cpp
  obstacle_motion_test.cpp soft_obstacles_test.cpp volumetric_body_test.cpp
  LIBS softplan_scene)

# The enumerations' name tables against the scene format reference (and the backend registry).
softplan_add_test(scene_enum_tests SOURCES enum_tables_test.cpp LIBS softplan_sim)

# A scene with soft obstacles read back into what the simulators build (build_soft_obstacle_model).
softplan_add_test(scene_soft_obstacle_tests SOURCES soft_obstacle_round_trip_test.cpp
  LIBS softplan_sim_core)
