# Installation and the CMake package (docs/embedding.md):
#   find_package(softplan) -> softplan::softplan (everything a program embedding a run needs) and
#   the per-layer targets softplan::base, ::geometry, ::scene, ::sim, ::plan, ::follow, ::run,
#   ::sweep, ::render; a softplan.pc for pkg-config (static libraries: `pkg-config --static`). The build
#   tree offers the same softplan:: names for add_subdirectory users.
include(CMakePackageConfigHelpers)

# The umbrella target.
add_library(softplan_all INTERFACE)
target_link_libraries(softplan_all INTERFACE softplan_sweep softplan_run softplan_render)

set(_softplan_exported
  softplan_base softplan_geometry softplan_scene softplan_sim_core softplan_sim_native
  softplan_sim_bullet softplan_sim softplan_plan softplan_follow softplan_run softplan_sweep
  softplan_render
  softplan_all)
foreach(_target IN LISTS _softplan_exported)
  string(REPLACE "softplan_" "" _name "${_target}")
  if(_name STREQUAL "all")
    set(_name softplan)
  endif()
  set_target_properties(${_target} PROPERTIES EXPORT_NAME ${_name})
  add_library(softplan::${_name} ALIAS ${_target})
endforeach()

set(SOFTPLAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/softplan)
# softplan_warnings and softplan_ompl are link-only dependencies of the static libraries (their
# compile options and include directories do not reach a consumer); they travel in the export set.
install(TARGETS ${_softplan_exported} softplan_warnings softplan_ompl
  EXPORT softplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT softplanTargets NAMESPACE softplan:: DESTINATION ${SOFTPLAN_CMAKE_DIR})
install(TARGETS softplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The public API only (docs/embedding.md): render/ and the internal headers under src/ serve the
# CLI, Python and the tests in this tree and are not installed.
install(DIRECTORY include/softplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/softplan/scenes)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

configure_package_config_file(cmake/softplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/softplanConfig.cmake INSTALL_DESTINATION ${SOFTPLAN_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/softplanConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/softplanConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/softplanConfigVersion.cmake DESTINATION ${SOFTPLAN_CMAKE_DIR})

# pkg-config: the libraries in link order (a static library before what it needs).
file(RELATIVE_PATH SOFTPLAN_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" SOFTPLAN_PC_TO_PREFIX "${SOFTPLAN_PC_TO_PREFIX}")
configure_file(cmake/softplan.pc.in ${CMAKE_CURRENT_BINARY_DIR}/softplan.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/softplan.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
