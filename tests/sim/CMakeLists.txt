softplan_add_test(sim_native_tests
  SOURCES
    sim_core_test.cpp
    material_monitor_test.cpp
    native_physics_test.cpp
    native_contact_test.cpp
    native_stiffness_test.cpp
    native_implicit_test.cpp
    stable_step_test.cpp
    native_edge_test.cpp
    native_control_test.cpp
    sheet_contact_test.cpp
    native_threads_test.cpp
    native_contact_threads_test.cpp
  LIBS softplan_sim_native Eigen3::Eigen)

# The native soft world: several bodies, soft-soft contact, pinned nodes, world snapshots.
softplan_add_test(sim_native_world_tests SOURCES native_soft_world_test.cpp
  LIBS softplan_sim_native Eigen3::Eigen)

# Typed snapshots on both backends (through the factory).
softplan_add_test(sim_snapshot_tests SOURCES snapshot_test.cpp LIBS softplan_sim)

# The goal test, the whole-body force patterns and the step's worker pool (sim core,
# backend-free).
softplan_add_test(sim_goal_tests SOURCES body_goal_test.cpp worker_pool_test.cpp
  LIBS softplan_sim_core)

# Moving obstacles on both backends (relative-frame contacts, kinematic bodies, the monitor).
softplan_add_test(sim_moving_tests SOURCES moving_obstacle_test.cpp LIBS softplan_sim)

# Crossings of soft surfaces and the soft obstacles' readings (sim core, hand-made geometry).
softplan_add_test(sim_soft_penetration_tests SOURCES soft_penetration_test.cpp
  LIBS softplan_sim_core)
# Soft worlds on both backends through the factory (the same scenes, compared), and the Bullet
# side alone against its measured figures.
softplan_add_test(sim_soft_parity_tests SOURCES soft_parity_test.cpp LIBS softplan_sim)

# Volumetric bodies on the native backend: the FEM kernels, the integrators with tets, and the
# analytic checks (cantilever, compressed block).
softplan_add_test(sim_fem_tests SOURCES elastic_kernels_test.cpp fem_analytic_test.cpp
  LIBS softplan_sim_native Eigen3::Eigen)
