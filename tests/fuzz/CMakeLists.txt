# libFuzzer targets (clang only): configure with -DSOFTPLAN_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14;
# scripts/fuzz.sh does it and runs each target for a bounded time on the shipped scenes.
foreach(target fuzz_scene_loader fuzz_obj)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE softplan_scene softplan_warnings)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The tet readers need the geometry layer only.
add_executable(fuzz_tet fuzz_tet.cpp)
target_link_libraries(fuzz_tet PRIVATE softplan_geometry softplan_warnings)
target_include_directories(fuzz_tet PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(fuzz_tet PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_tet PRIVATE -fsanitize=fuzzer)
