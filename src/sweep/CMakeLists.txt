# sweep: many runs from one spec (docs/sweeps.md): the spec, its expansion into runs with ids, the
# run statuses and reports read back, and the tables and OMPL benchmark logs made from them.
# Executing the runs (a process pool, Slurm) is the CLI's (src/app).
add_library(softplan_sweep STATIC
  sweep_spec.cpp
  sweep_plan.cpp
  run_inputs.cpp
  run_status.cpp
  statistics.cpp
  sweep_results.cpp
  ompl_log.cpp
)
target_link_libraries(softplan_sweep PUBLIC softplan_run
  PRIVATE softplan_warnings softplan_scene yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(softplan_sweep PRIVATE ${PROJECT_SOURCE_DIR}/src)
