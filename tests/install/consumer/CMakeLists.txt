# A project outside the tree that uses the installed package, as a pick pipeline would.
cmake_minimum_required(VERSION 3.22)
project(grasp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(grasp_planner 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE grasp::planner grasp::io)
