# sweep: many runs from one spec (docs/sweeps.md): the spec, its expansion into runs with ids, the
# run statuses and reports read back, and the tables and OMPL benchmark logs made from them.
# Executing the runs is here too: each run in a worker process (process_pool, sweep_runner) or
# as a Slurm array job (slurm_script), and the sweep's folder outputs (sweep_outputs); the CLI
# (src/app) only parses the command line and prints.
add_library(softplan_sweep STATIC
  sweep_spec.cpp
  sweep_plan.cpp
  run_inputs.cpp
  run_status.cpp
  statistics.cpp
  sweep_results.cpp
  ompl_log.cpp
  shell_command.cpp
  process_pool.cpp
  sweep_runner.cpp
  sweep_outputs.cpp
  slurm_script.cpp
)
target_link_libraries(softplan_sweep PUBLIC softplan_run
  PRIVATE softplan_warnings softplan_scene yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(softplan_sweep PRIVATE ${PROJECT_SOURCE_DIR}/src)
