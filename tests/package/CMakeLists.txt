# A consumer project of an installed softplan: configured with -DCMAKE_PREFIX_PATH=PREFIX by
# tests/package/consumer_test.sh.
cmake_minimum_required(VERSION 3.25)
project(softplan_consumer LANGUAGES CXX)
find_package(softplan 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
# No C++ standard set here: softplan::softplan carries cxx_std_20.
target_link_libraries(consumer PRIVATE softplan::softplan)
