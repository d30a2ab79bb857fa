# Command-line tools: flags, file I/O and exit codes only; the algorithms live in the modules.
# grasp::io, installed with the modules: the file formats a C++ pipeline shares with the
# tools (grasp files, hand files, the plan JSON, the mesh report, atomic writes).
# The HTML report's page, viewer and three.js (apps/report/), embedded as string literals.
set(GRASP_REPORT_FILES report/report.html report/three.min.js report/OrbitControls.js report/viewer.js)
foreach(file ${GRASP_REPORT_FILES})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${file} content)
  string(FIND "${content}" ")grasp_asset\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "apps/${file} contains the raw-string delimiter of report_assets.cc")
  endif()
  get_filename_component(stem ${file} NAME_WE)
  string(TOUPPER "${stem}" stem)
  set(GRASP_REPORT_${stem} "${content}")
endforeach()
set(GRASP_REPORT_PAGE "${GRASP_REPORT_REPORT}")
set(GRASP_REPORT_ORBIT "${GRASP_REPORT_ORBITCONTROLS}")
configure_file(report/report_assets.cc.in ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${GRASP_REPORT_FILES})

add_library(grasp_io grasp_json.cc mesh_report_io.cc plan_json.cc plan_read.cc file_io.cc report_html.cc plan_scene.cc
                     ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc)
add_library(grasp::io ALIAS grasp_io)
target_include_directories(grasp_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                           $<INSTALL_INTERFACE:include/grasp_planner> $<INSTALL_INTERFACE:include>)
set_target_properties(grasp_io PROPERTIES EXPORT_NAME io)
target_link_libraries(grasp_io PUBLIC grasp::planner grasp::stability grasp::geometry nlohmann_json::nlohmann_json)
# The tools' own plumbing (shared flags, the child-process import): not installed.
add_library(grasp_tools STATIC plan_options.cc isolated_import.cc)
add_library(grasp::tools ALIAS grasp_tools)
target_link_libraries(grasp_tools PUBLIC grasp::io CLI11::CLI11)
# The trials' set-up shared by grasp-sim and grasp-bench --simulate (Bullet, via grasp::trial).
add_library(grasp_trial_setup STATIC trial_setup.cc)
target_link_libraries(grasp_trial_setup PUBLIC grasp::io grasp::trial PRIVATE OpenMP::OpenMP_CXX)
# grasp-bench's dataset, table and runner (with the trials). Apart from grasp::tools so that
# grasp-plan, the other tools and the Python module compile neither them nor the trials:
# scripts/demo.sh builds grasp-plan alone.
add_library(grasp_bench_tools STATIC bench_table.cc bench_dataset.cc bench_runner.cc)
target_link_libraries(grasp_bench_tools PUBLIC grasp_tools grasp_trial_setup)
# assimp's assert handler, replaced in each executable that links this (assimp_assert.cc).
add_library(grasp_assimp_assert OBJECT assimp_assert.cc)
# The heap policy of a planning process (process_heap.h), for executables only.
add_library(grasp_process_heap OBJECT process_heap.cc)
target_include_directories(grasp_process_heap PUBLIC ${PROJECT_SOURCE_DIR})
# A dataset run's OpenMP wait policy (omp_wait_policy.h), for executables only.
add_library(grasp_omp_wait_policy OBJECT omp_wait_policy.cc)
target_include_directories(grasp_omp_wait_policy PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(grasp-stability grasp_stability_main.cc)
target_link_libraries(grasp-stability PRIVATE grasp::tools grasp_assimp_assert)

add_executable(grasp-inspect grasp_inspect_main.cc)
target_link_libraries(grasp-inspect PRIVATE grasp::tools grasp_assimp_assert)

add_executable(grasp-plan grasp_plan_main.cc)
target_link_libraries(grasp-plan PRIVATE grasp::tools grasp_assimp_assert grasp_process_heap)

add_executable(grasp-report grasp_report_main.cc)
target_link_libraries(grasp-report PRIVATE grasp::tools grasp_assimp_assert)

add_executable(grasp-bench grasp_bench_main.cc)
target_link_libraries(grasp-bench PRIVATE grasp_bench_tools grasp_assimp_assert grasp_process_heap grasp_omp_wait_policy)

add_executable(grasp-sim grasp_sim_main.cc)
target_link_libraries(grasp-sim PRIVATE grasp::tools grasp_trial_setup grasp_assimp_assert OpenMP::OpenMP_CXX)
