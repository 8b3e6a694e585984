# Google Benchmark targets (speed is measured here, never in timed unit tests).
# softplan_add_benchmark(NAME SOURCES... LIBS ...): one executable per area, in build/bin/.
function(softplan_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} softplan_warnings benchmark::benchmark
                                        benchmark::benchmark_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
endfunction()

softplan_add_benchmark(bench_native SOURCES bench_native.cpp LIBS softplan_sim_native)
softplan_add_benchmark(bench_render SOURCES bench_render.cpp LIBS softplan_render)
softplan_add_benchmark(bench_bullet SOURCES bench_bullet.cpp LIBS softplan_sim_bullet)
softplan_add_benchmark(bench_plan SOURCES bench_plan.cpp LIBS softplan_plan)
target_compile_definitions(bench_plan PRIVATE SOFTPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
softplan_add_benchmark(bench_soft_world SOURCES bench_soft_world.cpp LIBS softplan_sim_native)
softplan_add_benchmark(bench_fem SOURCES bench_fem.cpp LIBS softplan_sim_native Eigen3::Eigen)
