# Runs the built CLI (its path is the SOFTPLAN_CLI definition) over the bad-scene manifest and the
# shipped scenes.
softplan_add_test(app_cli_tests SOURCES validate_cli_test.cpp LIBS softplan_base)
add_dependencies(app_cli_tests softplan)

# `softplan run --frames` and its replay by `softplan render`.
softplan_add_test(app_frames_tests SOURCES run_frames_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(app_frames_tests softplan)

# The run directory's files (trajectory.csv, report.json) written from records and results.
softplan_add_test(app_outputs_tests SOURCES run_outputs_test.cpp LIBS softplan_app)

# The run folder: its lock, earlier outputs moved aside, atomic files, write errors with reasons.
softplan_add_test(app_run_directory_tests SOURCES run_directory_test.cpp LIBS softplan_app)
