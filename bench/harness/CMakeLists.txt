# The `softplan bench` harness: whole-run figures measured the way a user runs the program
# (docs/performance.md). Built always, since the CLI's `bench` command calls it; the Google
# Benchmark micro-benchmarks beside it (bench/) are optional.
add_library(softplan_bench_harness STATIC
  bench_suite.cpp
  bench_implicit.cpp
  bench_kernels.cpp
  bench_kinodynamic.cpp
  bench_narrow.cpp
  bench_sweep.cpp
  bench_soft.cpp
  bench_step.cpp
  bench_tet.cpp
  bench_threads.cpp
  bench_view.cpp
  planning_matrix.cpp
  data_directory.cpp
)
target_include_directories(softplan_bench_harness PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/bench>
                                                  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(softplan_bench_harness
  PUBLIC softplan_scene
  PRIVATE softplan_warnings softplan_run softplan_sweep softplan_sim softplan_plan softplan_render)
# The shipped scenes are found beside the binary (data_directory.hpp), never at a path of the
# machine that built it: BINDIR/../share/softplan as installed, and the build tree links its
# share/softplan/scenes to the source's scenes/.
file(RELATIVE_PATH SOFTPLAN_BIN_TO_DATA "/${CMAKE_INSTALL_BINDIR}"
  "/${CMAKE_INSTALL_DATADIR}/softplan")
file(MAKE_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${SOFTPLAN_BIN_TO_DATA})
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scenes
  ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${SOFTPLAN_BIN_TO_DATA}/scenes SYMBOLIC)
target_compile_definitions(softplan_bench_harness PRIVATE
  SOFTPLAN_BIN_TO_DATA="${SOFTPLAN_BIN_TO_DATA}")
