# Runs the built CLI (its path is the SOFTPLAN_CLI definition) over the bad-scene manifest and the
# shipped scenes.
softplan_add_test(app_cli_tests SOURCES validate_cli_test.cpp LIBS softplan_base)
add_dependencies(app_cli_tests softplan)

# `softplan run --frames` and its replay by `softplan render`.
softplan_add_test(app_frames_tests SOURCES run_frames_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json softplan_render)
add_dependencies(app_frames_tests softplan)

# The validators of numeric flags (cli_support.hpp): finite numbers in range, whole numbers.
softplan_add_test(app_cli_support_tests SOURCES cli_support_test.cpp LIBS softplan_app)

# `softplan render` with a frames.bin that is a FIFO, a device, a folder or too large.
softplan_add_test(app_render_input_tests SOURCES render_input_cli_test.cpp LIBS softplan_base)
add_dependencies(app_render_input_tests softplan)

# `softplan sweep` on the built CLI: the folder, resuming, kill deadlines, SIGTERM, collect.
softplan_add_test(app_sweep_cli_tests SOURCES sweep_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(app_sweep_cli_tests softplan)

# A sweep's OMPL benchmark logs through the real ompl_benchmark_statistics (ompl-demos).
add_test(NAME app_sweep_ompl_statistics
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_ompl_test.sh $<TARGET_FILE:softplan>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(app_sweep_ompl_statistics PROPERTIES LABELS sweep TIMEOUT 600)

# `softplan sweep --slurm` on a single-node Slurm cluster the test starts (as root); it fails,
# never skips, when the cluster cannot start.
add_test(NAME app_sweep_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_test.sh $<TARGET_FILE:softplan>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(app_sweep_slurm PROPERTIES LABELS "sweep;slurm" TIMEOUT 900)

# `softplan view`: the replay page in headless Chromium and its GLB.
softplan_add_test(app_view_cli_tests SOURCES view_cli_test.cpp LIBS softplan_render)
add_dependencies(app_view_cli_tests softplan)

# What every command shares: help text, the exit-code pointer, -q/-v, default folders, the video
# name, validate's mesh summaries.
softplan_add_test(app_cli_conventions_tests SOURCES cli_conventions_test.cpp LIBS softplan_base)
add_dependencies(app_cli_conventions_tests softplan)

# The README's Commands block, run as written in a scratch folder (all but `bench`).
add_test(NAME app_readme_commands
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands_test.sh $<TARGET_FILE:softplan>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(app_readme_commands PROPERTIES LABELS app TIMEOUT 300)

# `softplan export --format vtk`, read back by VTK's own XML reader (python3-vtk9).
softplan_add_test(app_export_cli_tests SOURCES export_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json softplan_render)
add_dependencies(app_export_cli_tests softplan)

# The GLB of `softplan view` imported by Assimp and checked against the glTF validator's rules.
softplan_add_test(app_view_glb_tests SOURCES view_glb_test.cpp
  LIBS nlohmann_json::nlohmann_json softplan_render assimp::assimp)
add_dependencies(app_view_glb_tests softplan)

# What render, view (run.glb, read by Assimp) and export (read by python3-vtk9) make of a run's
# soft obstacles, from a frame log written by the test.
softplan_add_test(app_soft_obstacle_outputs_tests SOURCES soft_obstacle_outputs_test.cpp
  LIBS nlohmann_json::nlohmann_json softplan_render softplan_geometry assimp::assimp)
add_dependencies(app_soft_obstacle_outputs_tests softplan)

# `run --frames` (RunFrames) with a test-double simulator holding soft obstacles.
softplan_add_test(app_soft_obstacle_frames_tests SOURCES soft_obstacle_frames_test.cpp
  LIBS softplan_app softplan_render)

# `run --frames` (RunFrames) colouring a volumetric body by its elements' principal strain, with a
# test-double simulator holding a stretched tet_box.
softplan_add_test(app_volumetric_frames_tests SOURCES volumetric_frames_test.cpp
  LIBS softplan_app softplan_render)
