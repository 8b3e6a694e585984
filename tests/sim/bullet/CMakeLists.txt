softplan_add_test(sim_bullet_tests SOURCES bullet_parameters_test.cpp bullet_simulator_test.cpp
                      bullet_pressure_test.cpp impact_test.cpp far_origin_test.cpp soft_world_test.cpp
                      bullet_tet_test.cpp LIBS
                      softplan_sim_bullet)

# Both backends through the factory on the shipped scenes (the narrow-gap check runs the
# planning loop of the run layer).
softplan_add_test(sim_parity_tests
  SOURCES
    parity_test.cpp
    mesh_contact_test.cpp
    tet_parity_test.cpp
  LIBS softplan_sim softplan_run)

# `softplan compare` end to end (runs the CLI).
softplan_add_test(compare_cli_tests
  SOURCES
    compare_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(compare_cli_tests softplan)
