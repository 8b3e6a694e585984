# The run layer through its API alone: free and planning drivers, records, results, reports.
softplan_add_test(run_tests
  SOURCES
    free_run_test.cpp
    planning_run_test.cpp
    report_json_test.cpp
    report_schema_enums_test.cpp
    kinodynamic_run_test.cpp
  LIBS softplan_run nlohmann_json::nlohmann_json)

# Shipped scenes moved 1e4 and 1e6 m from the origin against the same scenes at it.
softplan_add_test(run_far_from_origin_tests SOURCES far_from_origin_test.cpp
  LIBS softplan_run yaml-cpp)

# The run API against `softplan run` (runs the built CLI): the same trajectory, bit for bit.
softplan_add_test(run_cli_parity_tests SOURCES run_api_matches_cli_test.cpp LIBS softplan_run)
add_dependencies(run_cli_parity_tests softplan)

# The narrow-passage targets over fixed seeds (20 on the release build, 3 sanitized).
softplan_add_test(narrow_passage_tests SOURCES narrow_passage_test.cpp LIBS softplan_run)
if(SOFTPLAN_SANITIZE)
  target_compile_definitions(narrow_passage_tests PRIVATE SOFTPLAN_STAT_SEEDS=3)
endif()

# The run directory's files (trajectory.csv, report.json) written from records and results.
softplan_add_test(run_outputs_tests SOURCES run_outputs_test.cpp LIBS softplan_run)

# nodes.bin (run --record-nodes) and the in-memory record of softplan.run(record=...).
softplan_add_test(node_record_tests SOURCES node_record_test.cpp LIBS softplan_run)

# The run folder: its lock, earlier outputs moved aside, a user's files refused, no write through
# a link, atomic files, write errors with reasons.
softplan_add_test(run_directory_tests SOURCES run_directory_test.cpp output_folder_test.cpp
  LIBS softplan_run)

# A soft world on the spring-cloud test double: obstacle limits fail segments by name, report.json.
softplan_add_test(run_soft_world_tests SOURCES soft_world_run_test.cpp
  LIBS softplan_run nlohmann_json::nlohmann_json)

# A volumetric body on the native FEM: the element limits fail segments, report.json's body.
softplan_add_test(run_volumetric_tests SOURCES volumetric_run_test.cpp
  LIBS softplan_run nlohmann_json::nlohmann_json)
