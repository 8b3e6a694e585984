# Reliability: run-level bad input through the CLI, floating-point exceptions trapped
# in the native backend, determinism (golden hashes, two runs in one process), and the shipped
# scenes' regression outcomes (tests/regression/). docs/reliability.md explains each.
softplan_add_test(reliability_cli_tests SOURCES run_cases_test.cpp
  LIBS softplan_base nlohmann_json::nlohmann_json)
add_dependencies(reliability_cli_tests softplan)
if(SOFTPLAN_SANITIZE)
  # ASan reserves terabytes of address space: no `ulimit -v` cap on the sanitized build.
  target_compile_definitions(reliability_cli_tests PRIVATE SOFTPLAN_CASE_MEMORY_KB=0)
endif()

# Floating-point exceptions trapped around the native backend (feenableexcept in a fixture).
softplan_add_test(reliability_fp_trap_tests SOURCES fp_trap_test.cpp LIBS softplan_sim)

# Golden hashes of the native state (tests/regression/golden_hashes.txt), two runs in one process
# on both backends, two `softplan run` processes.
softplan_add_test(reliability_determinism_tests SOURCES determinism_test.cpp
  LIBS softplan_sim nlohmann_json::nlohmann_json)
add_dependencies(reliability_determinism_tests softplan)

# The shipped scenes' key outcomes against tests/regression/expected_outcomes.json.
softplan_add_test(reliability_regression_tests SOURCES regression_test.cpp
  LIBS softplan_base nlohmann_json::nlohmann_json)
add_dependencies(reliability_regression_tests softplan)

# The manifests decide which tests exist (one per line / scene): a change to one rebuilds its
# test, so that gtest_discover_tests lists the new set.
foreach(manifest run_cases hostile_cases hostile_meshes hostile_folders hostile_results)
  set_property(SOURCE run_cases_test.cpp APPEND PROPERTY OBJECT_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/${manifest}.txt)
endforeach()
set_property(SOURCE regression_test.cpp APPEND PROPERTY OBJECT_DEPENDS
  ${PROJECT_SOURCE_DIR}/tests/regression/expected_outcomes.json)
