# app: the CLI. Each command is one file registering itself with CLI11 (command_*.cpp).
add_library(softplan_app STATIC
  cli_support.cpp
  command_validate.cpp
  command_bench.cpp
  run_frames.cpp
  command_render.cpp
  progress_line.cpp
  command_run.cpp
  interrupt_guard.cpp
  command_compare.cpp
  command_sweep.cpp
  command_view.cpp
  command_export.cpp
  view_page.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/view_page_data.cpp
)
# The replay page is compiled in (view_page.hpp); editing it reconfigures.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/view/index.html SOFTPLAN_VIEW_HTML)
configure_file(view/view_page_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/view_page_data.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS view/index.html)
target_link_libraries(softplan_app PUBLIC softplan_scene CLI11::CLI11 PRIVATE softplan_warnings)
target_include_directories(softplan_app PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(softplan_app PRIVATE softplan_render softplan_bench_harness)
target_link_libraries(softplan_app PUBLIC softplan_run softplan_sweep)
target_link_libraries(softplan_app PUBLIC softplan_sim nlohmann_json::nlohmann_json)

add_executable(softplan main.cpp)
target_link_libraries(softplan PRIVATE softplan_app softplan_warnings)
