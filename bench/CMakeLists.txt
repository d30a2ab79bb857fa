# Google Benchmark programs; each measures against a baseline in the same binary.
add_executable(stability_benchmark stability_benchmark.cc)
target_link_libraries(stability_benchmark PRIVATE grasp::stability grasp_test_support benchmark::benchmark)

add_executable(geometry_benchmark geometry_benchmark.cc)
target_link_libraries(geometry_benchmark PRIVATE grasp::geometry fcl ccd benchmark::benchmark)
target_compile_definitions(geometry_benchmark PRIVATE GRASP_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

add_executable(planner_benchmark planner_benchmark.cc)
target_link_libraries(planner_benchmark PRIVATE grasp::planner benchmark::benchmark OpenMP::OpenMP_CXX)
target_compile_definitions(planner_benchmark PRIVATE GRASP_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

# The floor of issue 17 (bench/floor_bench.py): an OBJ read and an RSS tree, in a process of its own.
add_executable(mesh_floor mesh_floor.cc)
target_include_directories(mesh_floor PRIVATE ${TINYOBJLOADER_INCLUDE_DIR})
target_link_libraries(mesh_floor PRIVATE fcl ccd grasp_process_heap)
