softplan_add_test(plan_tests
  SOURCES
    default_planner_test.cpp
    roadmap_cache_test.cpp
    roadmap_sampler_test.cpp
    roadmap_test.cpp
    scene_roadmap_test.cpp
  LIBS softplan_plan)

# The deformation-cost estimate and the least-cost routes over soft obstacles (statistical over
# fixed seeds).
softplan_add_test(deformation_cost_tests SOURCES deformation_cost_test.cpp LIBS softplan_plan)
# The estimate against the simulated elastic energy of a soft obstacle the body passes (skips on a
# backend without soft obstacles; SOFTPLAN_DEFORMATION_SCENE measures a scene's planned path).
softplan_add_test(deformation_measure_tests
  SOURCES deformation_measure_test.cpp LIBS softplan_plan softplan_sim)

# The planner registry, and a planner registered from the test tree (straight_line_planner.hpp)
# loaded and run end to end.
softplan_add_test(planner_registry_tests SOURCES planner_registry_test.cpp LIBS softplan_run)

# `softplan run` end to end (runs the built CLI).
softplan_add_test(run_cli_tests SOURCES run_cli_test.cpp LIBS softplan_base nlohmann_json::nlohmann_json)
add_dependencies(run_cli_tests softplan)

# The kinodynamic planners over a native body (statistical over fixed seeds).
softplan_add_test(kinodynamic_tests SOURCES kinodynamic_test.cpp LIBS softplan_plan softplan_sim)

# Every plan owns its randomness: K plans in K threads equal the same plans one after another
# (each planner kind and sampler, the kinodynamic planners, the whole run API), and OMPL's log
# output is quieted per thread (src/plan/ompl_log.hpp, hence OMPL here). Also the one binary the
# ThreadSanitizer build runs (scripts/test.sh, preset tsan).
softplan_add_test(thread_determinism_tests
  SOURCES thread_determinism_test.cpp run_thread_determinism_test.cpp ompl_log_test.cpp
  LIBS softplan_run softplan_ompl nlohmann_json::nlohmann_json)
