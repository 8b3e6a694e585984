softplan_add_test(sim_native_tests
  SOURCES
    native_physics_test.cpp
    native_contact_test.cpp
  LIBS softplan_sim_native)
