# libFuzzer targets (GRASP_FUZZ=ON, clang): scripts/fuzz.sh builds them with ASan + UBSan
# and runs each on its seed corpus in corpus/<target>/. docs/bad-inputs.md has the figures.
foreach(target fuzz_grasp_json fuzz_hand_json fuzz_mesh_import)
  add_executable(${target} ${target}.cc)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE grasp::io)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
