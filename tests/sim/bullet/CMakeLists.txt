softplan_add_test(sim_bullet_tests SOURCES bullet_parameters_test.cpp bullet_simulator_test.cpp LIBS
                      softplan_sim_bullet)

# Both backends through the factory on the shipped scenes.
softplan_add_test(sim_parity_tests
  SOURCES
    parity_test.cpp
  LIBS softplan_sim)
