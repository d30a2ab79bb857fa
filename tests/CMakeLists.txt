include(GoogleTest)

add_library(grasp_test_support
  stability/energy_model.cc
  stability/random_grasps.cc)
target_include_directories(grasp_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grasp_test_support PUBLIC grasp::stability)

function(grasp_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE grasp_test_support grasp_bench_tools GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

grasp_add_test(grasp_stiffness_test stability/grasp_stiffness_test.cc)
grasp_add_test(coupled_load_test stability/coupled_load_test.cc)
grasp_add_test(grip_force_test stability/grip_force_test.cc)
grasp_add_test(modal_analysis_test stability/modal_analysis_test.cc)
grasp_add_test(grasp_analysis_test stability/grasp_analysis_test.cc)
grasp_add_test(contact_test stability/contact_test.cc)
grasp_add_test(grasp_quality_test stability/grasp_quality_test.cc)
grasp_add_test(grasp_json_test apps/grasp_json_test.cc)
target_compile_definitions(grasp_json_test PRIVATE GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
grasp_add_test(plan_read_test apps/plan_read_test.cc)
target_compile_definitions(plan_read_test PRIVATE GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
grasp_add_test(bench_table_test apps/bench_table_test.cc)
grasp_add_test(process_heap_test apps/process_heap_test.cc)
target_link_libraries(process_heap_test PRIVATE grasp_process_heap)
grasp_add_test(bench_dataset_test apps/bench_dataset_test.cc)
grasp_add_test(bench_runner_test apps/bench_runner_test.cc)
grasp_add_test(isolated_import_test apps/isolated_import_test.cc)
target_link_libraries(isolated_import_test PRIVATE grasp_assimp_assert)
target_compile_definitions(isolated_import_test PRIVATE GRASP_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")
target_compile_definitions(bench_runner_test PRIVATE GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_test(NAME grasp_stability_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/grasp_stability_cli_test.sh
                 $<TARGET_FILE:grasp-stability> ${PROJECT_SOURCE_DIR})

add_library(grasp_geometry_test_support geometry/analytic_meshes.cc)
target_include_directories(grasp_geometry_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grasp_geometry_test_support PUBLIC grasp::geometry)

# grasp_add_geometry_test(NAME SOURCES... [COST N]): COST puts a slow test's cases early in a
# parallel ctest run instead of last.
function(grasp_add_geometry_test name)
  cmake_parse_arguments(ARG "" "COST" "" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE grasp_geometry_test_support assimp::assimp GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE GRASP_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
                                             GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_COST)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST ${ARG_COST})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

grasp_add_geometry_test(mesh_validation_test geometry/mesh_validation_test.cc)
grasp_add_geometry_test(mesh_loader_test geometry/mesh_loader_test.cc)
grasp_add_geometry_test(obj_import_test geometry/obj_import_test.cc)
grasp_add_geometry_test(ycb_meshes_test geometry/ycb_meshes_test.cc)
add_test(NAME grasp_inspect_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/grasp_inspect_cli_test.sh
                 $<TARGET_FILE:grasp-inspect> ${PROJECT_SOURCE_DIR}/../shared/meshes)
grasp_add_geometry_test(curvature_test geometry/curvature_test.cc)
grasp_add_geometry_test(scene_export_test geometry/scene_export_test.cc)
grasp_add_geometry_test(surface_query_test geometry/surface_query_test.cc)
grasp_add_geometry_test(surface_sampling_test geometry/surface_sampling_test.cc)
grasp_add_geometry_test(clearance_test geometry/clearance_test.cc COST 30)  # its 120k-triangle brute force: 40 s under ASan
target_link_libraries(clearance_test PRIVATE fcl ccd)  # FCL's half-space, the table check's oracle

function(grasp_add_planner_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE grasp::planner grasp_geometry_test_support GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE GRASP_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST 25)  # whole plans: start early
endfunction()

grasp_add_planner_test(grasp_planner_test planner/grasp_planner_test.cc)
foreach(stage hand_model force_balance surface_refinement contact_sets contact_sites placement grasp_selection
              object_model concurrent_plans grasp_robustness)
  grasp_add_planner_test(${stage}_test planner/${stage}_test.cc)
endforeach()
target_link_libraries(concurrent_plans_test PRIVATE grasp::tools)  # the hand file reader
target_link_libraries(object_model_test PRIVATE OpenMP::OpenMP_CXX)  # sets the thread count
target_compile_definitions(concurrent_plans_test PRIVATE GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Real hands: re-checked with the test's own URDF walk (tinyxml2) and FCL on the posed meshes.
find_package(tinyxml2 REQUIRED)
# The independent re-check of posed hands (own URDF walk, sampled link surfaces, exact signed
# distance): the hand tests and the hand-recheck tool of BENCHMARKS.md ("Real hands").
add_library(grasp_hand_recheck planner/hand_recheck.cc)
target_include_directories(grasp_hand_recheck PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grasp_hand_recheck PUBLIC grasp::tools tinyxml2::tinyxml2)
add_executable(hand-recheck tools/hand_recheck_main.cc)
target_link_libraries(hand-recheck PRIVATE grasp_hand_recheck grasp_assimp_assert)
add_executable(urdf_hand_test planner/urdf_hand_test.cc)
target_link_libraries(urdf_hand_test PRIVATE grasp_hand_recheck grasp_geometry_test_support grasp::tools tinyxml2::tinyxml2 fcl ccd
                                     OpenMP::OpenMP_CXX GTest::gtest_main)
target_compile_definitions(urdf_hand_test PRIVATE GRASP_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
                                                  GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(urdf_hand_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST 40)
add_test(NAME grasp_plan_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/grasp_plan_cli_test.sh
                 $<TARGET_FILE:grasp-plan> $<TARGET_FILE:grasp-stability> ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:subdivide-mesh>)
add_test(NAME grasp_bench_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/grasp_bench_cli_test.sh
                 $<TARGET_FILE:grasp-bench> $<TARGET_FILE:grasp-plan> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_SOURCE_DIR}/../shared/meshes)
# The job script of docs/grasp-bench.md on a one-node Slurm cluster started by the test
# (about a minute; scripts/install-deps.sh installs slurm-wlm and munge).
add_test(NAME slurm_cluster
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/slurm_cluster_test.sh
                 $<TARGET_FILE_DIR:grasp-bench> ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/../shared/meshes)
set_tests_properties(slurm_cluster PROPERTIES TIMEOUT 900)
add_test(NAME report_browser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/report_browser_test.sh
                 $<TARGET_FILE:grasp-plan> $<TARGET_FILE:grasp-report> ${PROJECT_SOURCE_DIR})
set_tests_properties(report_browser PROPERTIES TIMEOUT 900)
add_test(NAME install_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# Test helper: finer copies of a mesh for the large-mesh benchmarks (BENCHMARKS.md).
add_executable(subdivide-mesh tools/subdivide_mesh.cc)
target_link_libraries(subdivide-mesh PRIVATE grasp::geometry)

# The fuzz targets' seed corpora and past findings, replayed without libFuzzer (any
# compiler): an input that once crashed stays a test (scripts/fuzz.sh runs the fuzzers).
foreach(target grasp_json hand_json mesh_import plan_json urdf_hand)
  add_executable(fuzz_${target}_replay fuzz/fuzz_${target}.cc fuzz/replay_main.cc)
  target_link_libraries(fuzz_${target}_replay PRIVATE grasp::tools grasp_assimp_assert)
  add_test(NAME fuzz_${target}_corpus COMMAND fuzz_${target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
endforeach()
# The URDF target reads the bundled hands' meshes and parses with urdfdom itself.
target_compile_definitions(fuzz_urdf_hand_replay PRIVATE GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(fuzz_urdf_hand_replay PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(fuzz_urdf_hand_replay PRIVATE ${urdfdom_LIBRARIES})

# The longest tests start first. ctest runs tests in descending COST under -j; on a clean
# clone (CI) it has no timing history, and a long test declared late would run alone at
# the end. Figures: seconds under the sanitizers, about 10x the Release ones.
set_tests_properties(grasp_bench_cli PROPERTIES COST 140)
set_tests_properties(grasp_plan_cli PROPERTIES COST 70)
set_tests_properties(slurm_cluster PROPERTIES COST 60)
set_tests_properties(report_browser PROPERTIES COST 40)
set_tests_properties(install_consumer PROPERTIES COST 10)

grasp_add_planner_test(grasp_trial_test stability/grasp_trial_test.cc)
target_link_libraries(grasp_trial_test PRIVATE grasp::trial)
add_test(NAME grasp_sim_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/grasp_sim_cli_test.sh
                 $<TARGET_FILE:grasp-plan> $<TARGET_FILE:grasp-sim> ${PROJECT_SOURCE_DIR}/../shared/meshes)

# The examples the docs show, run as written (tests/docs/run_doc_examples.py): a marked
# block's commands must succeed and print what the doc quotes. The order matters: the
# README's plan.json is read by docs/grasp-plan.md's example.
if(Python3_EXECUTABLE)
  set(GRASP_DOC_PYTHON ${Python3_EXECUTABLE})  # Debian's, with numpy, for the Python examples
else()
  find_program(GRASP_DOC_PYTHON NAMES python3 REQUIRED)
endif()
add_test(NAME doc_examples
         COMMAND ${GRASP_DOC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_examples.py
                 --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/grasp-plan.md
                 ${PROJECT_SOURCE_DIR}/docs/python.md ${PROJECT_SOURCE_DIR}/docs/report.md
                 ${PROJECT_SOURCE_DIR}/hands/README.md)
set_tests_properties(doc_examples PROPERTIES TIMEOUT 300)
# The docs' C++ examples, compiled against the installed package and run (a consumer's
# build, as install_consumer's; tests/docs/doc_examples_cpp.sh).
add_test(NAME doc_examples_cpp
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/doc_examples_cpp.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${GRASP_DOC_PYTHON} ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/grasp-plan.md)
set_tests_properties(doc_examples_cpp PROPERTIES TIMEOUT 600 COST 30)
