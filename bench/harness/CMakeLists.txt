# The `softplan bench` harness: whole-run figures measured the way a user runs the program
# (docs/performance.md). Built always, since the CLI's `bench` command calls it; the Google
# Benchmark micro-benchmarks beside it (bench/) are optional.
add_library(softplan_bench_harness STATIC
  bench_suite.cpp
  bench_implicit.cpp
  bench_kinodynamic.cpp
  bench_sweep.cpp
  bench_view.cpp
  planning_matrix.cpp
)
target_include_directories(softplan_bench_harness PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/bench>
                                                  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(softplan_bench_harness
  PUBLIC softplan_scene
  PRIVATE softplan_warnings softplan_run softplan_sweep softplan_sim softplan_plan softplan_render)
# Running a shell command (shell_command.hpp) is still part of the CLI layer: the harness and the
# CLI link each other until it moves below both (CMake repeats the pair on the link line).
target_link_libraries(softplan_bench_harness PRIVATE softplan_app)
target_compile_definitions(softplan_bench_harness PRIVATE SOFTPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
