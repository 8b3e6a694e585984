# One GoogleTest executable per layer; tests mirror the source tree.
include(GoogleTest)

# softplan_add_test(NAME SOURCES... LIBS ...)
function(softplan_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} softplan_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    SOFTPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SOFTPLAN_CLI="$<TARGET_FILE:softplan>"
    SOFTPLAN_PYTHON="${SOFTPLAN_PYTHON}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

# tests/fuzz is built separately (clang, scripts/fuzz.sh); tests/support holds shared headers.
foreach(layer geometry scene sim sim/bullet plan follow run sweep render app reliability style)
  add_subdirectory(${layer})
endforeach()

# The installed package: find_package(softplan) and pkg-config consumers (not under the
# sanitizers, whose libraries a plain consumer does not link).
if(NOT SOFTPLAN_SANITIZE)
  add_test(NAME package_consumer
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/package/consumer_test.sh ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/package_consumer
            $<$<BOOL:${SOFTPLAN_BUILD_PYTHON}>:${SOFTPLAN_PYTHON}>)
  set_tests_properties(package_consumer PROPERTIES LABELS package TIMEOUT 600)
  add_test(NAME package_installed_headers
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/package/installed_headers_test.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_BINARY_DIR}/package_headers)
  set_tests_properties(package_installed_headers PROPERTIES LABELS package TIMEOUT 600)
  # What the installed files must not hold: the build machine's source or build folder,
  # references to an issue tracker (each finding listed as FILE:LINE). A sanitized build's
  # libraries name their source files for the sanitizer's reports, so it is a release check.
  add_test(NAME package_installed_files
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/package/installed_files_test.sh ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/package_files)
  set_tests_properties(package_installed_files PROPERTIES LABELS package TIMEOUT 600)
endif()

# The API reference of the installed headers: every public name documented (docs/Doxyfile,
# warnings are errors).
find_program(SOFTPLAN_DOXYGEN doxygen REQUIRED)
add_test(NAME api_reference_doxygen
  COMMAND ${CMAKE_COMMAND} -E env SOFTPLAN_DOXYGEN_OUT=${CMAKE_BINARY_DIR}/api-reference
          ${SOFTPLAN_DOXYGEN} docs/Doxyfile
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(api_reference_doxygen PROPERTIES LABELS style TIMEOUT 300)

# Every header that declares functions has a source of the same name (scripts/header_sources.py).
add_test(NAME header_per_source
  COMMAND ${SOFTPLAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/header_sources.py ${PROJECT_SOURCE_DIR})
set_tests_properties(header_per_source PROPERTIES LABELS style)

# The Python bindings (pytest, Debian's interpreter and packages).
if(SOFTPLAN_BUILD_PYTHON)
  add_test(NAME python_bindings
    COMMAND ${SOFTPLAN_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
            --ignore=${PROJECT_SOURCE_DIR}/tests/python/test_docs_typing.py)
  set_tests_properties(python_bindings PROPERTIES LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SOFTPLAN_CLI=$<TARGET_FILE:softplan>;SOFTPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # mypy --strict on docs/python.md's examples with the package's stubs: a test of its own, so
  # that its ~10 s (a cold mypy) run beside the binding tests.
  add_test(NAME python_docs_typing
    COMMAND ${SOFTPLAN_PYTHON} -m pytest -q -p no:cacheprovider
            ${PROJECT_SOURCE_DIR}/tests/python/test_docs_typing.py)
  set_tests_properties(python_docs_typing PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SOFTPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# One version (CMakeLists.txt's project VERSION) everywhere it is shown, and the Python package
# as a pip user gets it: `pip install .` and `python3 -m build` (a fresh venv each, offline). The
# pip builds compile with 2 jobs; SOFTPLAN_WERROR is passed on so that their flags match this
# build's and ccache reuses its objects. The sdist step and pip both write
# src/python/softplan.egg-info, hence the lock.
if(NOT SOFTPLAN_SANITIZE)
  add_test(NAME package_version
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/package/version_test.sh ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/package_version
            $<$<BOOL:${SOFTPLAN_BUILD_PYTHON}>:${SOFTPLAN_PYTHON}>)
  set_tests_properties(package_version PROPERTIES LABELS package TIMEOUT 120)
  foreach(_test pip_install build_sdist_wheel)
    add_test(NAME package_${_test}
      COMMAND bash ${PROJECT_SOURCE_DIR}/tests/package/${_test}_test.sh ${PROJECT_SOURCE_DIR}
              ${CMAKE_BINARY_DIR}/package_${_test})
    set_tests_properties(package_${_test} PROPERTIES LABELS "package;python" TIMEOUT 1800
      PROCESSORS 2 RESOURCE_LOCK softplan_egg_info
      ENVIRONMENT "SOFTPLAN_CMAKE_ARGS=-DSOFTPLAN_WERROR=$<BOOL:${SOFTPLAN_WERROR}>")
  endforeach()
endif()
