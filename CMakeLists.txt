cmake_minimum_required(VERSION 3.25)
project(softplan VERSION 0.1.0 LANGUAGES C CXX)

# Layers and their one-way dependencies (docs/architecture.md):
#   app -> run -> plan/follow -> sim -> scene -> geometry -> base;  render -> scene/geometry only.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The static libraries also go into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

option(SOFTPLAN_WERROR "Treat warnings as errors" OFF)
option(SOFTPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOFTPLAN_BUILD_TESTS "Build the unit tests" ON)
option(SOFTPLAN_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
# The Python bindings (pybind11) are built by default; not under the sanitizers, whose runtime a
# Python interpreter does not load (docs/python.md).
option(SOFTPLAN_BUILD_PYTHON "Build the Python bindings" ON)
if(SOFTPLAN_SANITIZE)
  set(SOFTPLAN_BUILD_PYTHON OFF)
endif()
# The interpreter the bindings are built for and the Python tests run with: Debian's, whose
# packages (python3-numpy, python3-pytest, python3-jsonschema) scripts/install-deps.sh installs,
# whatever other python3 comes first on PATH.
set(SOFTPLAN_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter for bindings and tests")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(cmake/Warnings.cmake)
include(cmake/Dependencies.cmake)

# Deterministic floating point: no fused multiply-add contraction, no -march=native.
add_compile_options(-ffp-contract=off)
# Position-independent code (above) must not cost inlining: nothing here is interposed at run
# time, so GCC may inline and devirtualise across functions as in a non-PIC build.
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
if(SOFTPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
include(cmake/ThreadSanitizer.cmake)

option(SOFTPLAN_FUZZ "Build only the libFuzzer targets (clang)" OFF)
if(SOFTPLAN_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fsanitize=fuzzer-no-link -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(src/base)
  add_subdirectory(src/geometry)
  add_subdirectory(src/scene)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(src/base)
add_subdirectory(src/geometry)
add_subdirectory(src/scene)
add_subdirectory(src/sim)
add_subdirectory(src/plan)
add_subdirectory(src/follow)
add_subdirectory(src/run)
add_subdirectory(src/sweep)
add_subdirectory(render)
add_subdirectory(bench/harness)
add_subdirectory(src/app)
add_subdirectory(src/python)
include(cmake/Package.cmake)

if(SOFTPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOFTPLAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
