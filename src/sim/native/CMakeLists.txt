# The native pressure soft-body backend (docs/simulator.md).
add_library(softplan_sim_native STATIC
  force_kernels.cpp
  implicit_euler.cpp
  contacts.cpp
  native_simulator.cpp
)
target_link_libraries(softplan_sim_native PUBLIC softplan_sim_core PRIVATE softplan_warnings)
