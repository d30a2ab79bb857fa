# Google Benchmark programs; each measures against a baseline in the same binary.
add_executable(stability_benchmark stability_benchmark.cc)
target_link_libraries(stability_benchmark PRIVATE grasp::stability grasp_test_support benchmark::benchmark)
