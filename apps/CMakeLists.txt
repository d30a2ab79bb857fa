# Command-line tools: flags, file I/O and exit codes only; the algorithms live in the modules.
add_library(grasp_io grasp_json.cc mesh_report_io.cc plan_json.cc plan_options.cc file_io.cc
  bench_table.cc bench_dataset.cc bench_runner.cc)
add_library(grasp::io ALIAS grasp_io)
target_include_directories(grasp_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grasp_io PUBLIC grasp::planner grasp::stability grasp::geometry nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(grasp-stability grasp_stability_main.cc)
target_link_libraries(grasp-stability PRIVATE grasp::io CLI11::CLI11)

add_executable(grasp-inspect grasp_inspect_main.cc)
target_link_libraries(grasp-inspect PRIVATE grasp::io CLI11::CLI11)

add_executable(grasp-plan grasp_plan_main.cc)
target_link_libraries(grasp-plan PRIVATE grasp::io CLI11::CLI11)

add_executable(grasp-bench grasp_bench_main.cc)
target_link_libraries(grasp-bench PRIVATE grasp::io CLI11::CLI11)
