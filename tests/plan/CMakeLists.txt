softplan_add_test(plan_tests
  SOURCES
    roadmap_test.cpp
    scene_roadmap_test.cpp
  LIBS softplan_plan)

softplan_add_test(planning_run_tests
  SOURCES
    planning_run_test.cpp
  LIBS softplan_app softplan_sim)
