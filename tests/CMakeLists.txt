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
    SOFTPLAN_CLI="$<TARGET_FILE:softplan>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

# tests/fuzz is built separately (clang, scripts/fuzz.sh); tests/support holds shared headers.
foreach(layer geometry scene sim sim/bullet plan follow run render app reliability)
  add_subdirectory(${layer})
endforeach()
