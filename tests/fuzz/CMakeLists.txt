# libFuzzer targets (GRASP_FUZZ=ON, clang): scripts/fuzz.sh builds them with ASan + UBSan
# and runs each on its seed corpus in corpus/<target>/. docs/bad-inputs.md has the figures.
# They link only the readers they fuzz (not the whole grasp_io with the tools' plumbing),
# which keeps this instrumented build short in CI.
add_library(grasp_fuzz_readers STATIC ${PROJECT_SOURCE_DIR}/apps/grasp_json.cc ${PROJECT_SOURCE_DIR}/apps/plan_json.cc
                                      ${PROJECT_SOURCE_DIR}/apps/plan_read.cc
                                      ${PROJECT_SOURCE_DIR}/apps/isolated_import.cc)
target_include_directories(grasp_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grasp_fuzz_readers PUBLIC grasp::planner grasp::stability grasp::geometry
                      nlohmann_json::nlohmann_json)
foreach(target fuzz_grasp_json fuzz_hand_json fuzz_mesh_import fuzz_plan_json fuzz_urdf_hand)
  add_executable(${target} ${target}.cc ${PROJECT_SOURCE_DIR}/apps/assimp_assert.cc)
  target_link_libraries(${target} PRIVATE grasp_fuzz_readers)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_urdf_hand PRIVATE GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(fuzz_urdf_hand PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(fuzz_urdf_hand PRIVATE ${urdfdom_LIBRARIES})
