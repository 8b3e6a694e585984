# The native pressure soft-body backend (docs/simulator.md).
add_library(softplan_sim_native STATIC
  force_kernels.cpp
  elastic_kernels.cpp
  block_hessian.cpp
  linear_solver.cpp
  implicit_euler.cpp
  stable_step.cpp
  contacts.cpp
  native_simulator.cpp
  soft_contacts.cpp
  native_world.cpp
  native_factory.cpp
)
target_link_libraries(softplan_sim_native PUBLIC softplan_sim_core
  PRIVATE softplan_warnings Eigen3::Eigen)
# The force kernels' per-spring and per-face passes vectorise their square roots only when sqrt
# need not set errno (its argument is a squared length, never negative; results are unchanged).
set_source_files_properties(force_kernels.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
