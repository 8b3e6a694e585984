# run: the run layer between plan/follow and the CLI (docs/architecture.md): a run context, the
# free and planning drivers, step records for observers, the in-memory result and its report,
# and the run folder they are written into (its lock, manifest and atomic files), which `run`,
# `compare`, `view` and a sweep's runs share.
add_library(softplan_run STATIC
  run.cpp
  run_context.cpp
  bounded_work.cpp
  run_result.cpp
  start_result.cpp
  step_recorder.cpp
  free_run.cpp
  planning_run.cpp
  kinodynamic_run.cpp
  report_json.cpp
  output_folder.cpp
  run_directory.cpp
  run_outputs.cpp
  node_record.cpp
  build_facts.cpp
  surface_strain.cpp
)
target_link_libraries(softplan_run PUBLIC softplan_plan softplan_follow softplan_sim
  PRIVATE softplan_warnings nlohmann_json::nlohmann_json)
target_include_directories(softplan_run PRIVATE ${PROJECT_SOURCE_DIR}/src)

# report.json's "build" object (build_facts.cpp): the library versions come from their headers,
# the source revision from a file generated at every build (cmake/SourceRevision.cmake) that
# changes only when the revision does.
target_link_libraries(softplan_run PRIVATE softplan_ompl PkgConfig::BULLET assimp::assimp)
set(_revision_source ${CMAKE_CURRENT_BINARY_DIR}/generated/source_revision.cpp)
add_custom_target(softplan_source_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DTEMPLATE=${PROJECT_SOURCE_DIR}/cmake/source_revision.cpp.in -DOUTPUT=${_revision_source}
          -P ${PROJECT_SOURCE_DIR}/cmake/SourceRevision.cmake
  BYPRODUCTS ${_revision_source}
  VERBATIM)
target_sources(softplan_run PRIVATE ${_revision_source})
add_dependencies(softplan_run softplan_source_revision)
