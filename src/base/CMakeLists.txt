# base: the vocabulary every layer shares (Diagnostic, Result, exit codes, the version) and the
# checked file reader and writer. The build tree's internal headers (src/LAYER/NAME.hpp,
# included as "LAYER/NAME.hpp") reach every target in the tree through this target; an installed
# softplan offers include/softplan only.
add_library(softplan_base STATIC
  diagnostic.cpp
  input_file.cpp
  output_file.cpp
  version.cpp
)
target_include_directories(softplan_base PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The public headers use C++20 (std::span, designated initialisers): consumers get it too.
target_compile_features(softplan_base PUBLIC cxx_std_20)
target_link_libraries(softplan_base PRIVATE softplan_warnings)
target_compile_definitions(softplan_base PRIVATE SOFTPLAN_VERSION="${PROJECT_VERSION}")
