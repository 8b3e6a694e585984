softplan_add_test(plan_tests
  SOURCES
    roadmap_cache_test.cpp
    roadmap_sampler_test.cpp
    roadmap_test.cpp
    scene_roadmap_test.cpp
  LIBS softplan_plan)

# `softplan run` end to end (runs the built CLI).
softplan_add_test(run_cli_tests SOURCES run_cli_test.cpp LIBS softplan_base nlohmann_json::nlohmann_json)
add_dependencies(run_cli_tests softplan)

# The kinodynamic planners over a native body (statistical over fixed seeds).
softplan_add_test(kinodynamic_tests SOURCES kinodynamic_test.cpp LIBS softplan_plan softplan_sim)
