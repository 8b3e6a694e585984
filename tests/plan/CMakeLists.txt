softplan_add_test(plan_tests
  SOURCES
    roadmap_test.cpp
    scene_roadmap_test.cpp
  LIBS softplan_plan)
