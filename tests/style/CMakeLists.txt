# House rules a script checks. No production function over 80 lines without a one-line
# `// long: reason` directly above it (scripts/function_lengths.py); the two fixtures prove the
# script rejects a long function without a reason and accepts one with it.
set(_function_lengths ${SOFTPLAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py)
add_test(NAME function_lengths
  COMMAND ${_function_lengths} src render/src render/include include bench
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME function_lengths_rejects_unexplained
  COMMAND ${_function_lengths} ${CMAKE_CURRENT_SOURCE_DIR}/too_long.cpp.in)
add_test(NAME function_lengths_accepts_reason
  COMMAND ${_function_lengths} ${CMAKE_CURRENT_SOURCE_DIR}/long_with_reason.cpp.in)
set_tests_properties(function_lengths_rejects_unexplained PROPERTIES WILL_FAIL TRUE)
set_tests_properties(function_lengths function_lengths_rejects_unexplained
                     function_lengths_accepts_reason PROPERTIES LABELS style TIMEOUT 120)
