softplan_add_test(sim_native_tests
  SOURCES
    sim_core_test.cpp
    native_physics_test.cpp
    native_contact_test.cpp
    native_stiffness_test.cpp
    native_edge_test.cpp
    native_control_test.cpp
  LIBS softplan_sim_native)

# The free run and its report files, compiled from src/app directly so that this test does not
# depend on the rest of the CLI.
softplan_add_test(sim_run_tests
  SOURCES
    run_report_test.cpp
    ${PROJECT_SOURCE_DIR}/src/app/run_report.cpp
    ${PROJECT_SOURCE_DIR}/src/app/free_run.cpp
    ${PROJECT_SOURCE_DIR}/src/app/cli_support.cpp
  LIBS softplan_sim nlohmann_json::nlohmann_json)
