# Google Benchmark programs; each measures against a baseline in the same binary.
add_executable(stability_benchmark stability_benchmark.cc)
target_link_libraries(stability_benchmark PRIVATE grasp::stability grasp_test_support benchmark::benchmark)

add_executable(geometry_benchmark geometry_benchmark.cc)
target_link_libraries(geometry_benchmark PRIVATE grasp::geometry fcl ccd benchmark::benchmark)
target_compile_definitions(geometry_benchmark PRIVATE GRASP_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

add_executable(planner_benchmark planner_benchmark.cc)
target_link_libraries(planner_benchmark PRIVATE grasp::planner grasp::io benchmark::benchmark OpenMP::OpenMP_CXX)
target_compile_definitions(planner_benchmark PRIVATE GRASP_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
                                                     GRASP_HANDS="${PROJECT_SOURCE_DIR}/hands")

# The floor of issue 17 (bench/floor_bench.py): an OBJ read and an RSS tree, in a process of its own.
add_executable(mesh_floor mesh_floor.cc)
target_include_directories(mesh_floor PRIVATE ${TINYOBJLOADER_INCLUDE_DIR})
target_link_libraries(mesh_floor PRIVATE fcl ccd grasp_process_heap)

# Issue 15's concavity test for choosing the trials' physics engine: built when MuJoCo 2.2 and
# Bullet 3.24 (double precision) are installed (scripts/install-deps.sh adds them).
# MuJoCo by its header and library: Debian's mujocoConfig.cmake names an include directory of
# libqhull-dev that it does not depend on.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(BULLET64 QUIET bullet-float64)
endif()
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY AND BULLET64_FOUND)
  add_executable(engine_concavity engine_concavity.cc)
  target_include_directories(engine_concavity SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR} ${BULLET64_INCLUDE_DIRS})
  target_compile_options(engine_concavity PRIVATE ${BULLET64_CFLAGS_OTHER})
  target_link_libraries(engine_concavity PRIVATE grasp::geometry ${MUJOCO_LIBRARY} ${BULLET64_LINK_LIBRARIES})
  add_test(NAME engine_concavity
           COMMAND engine_concavity --check ${PROJECT_SOURCE_DIR}/../shared/meshes/ycb_024_bowl.obj
                   ${PROJECT_SOURCE_DIR}/../shared/meshes/ycb_025_mug.obj)
else()
  message(STATUS "engine_concavity not built: needs libmujoco-dev and libbullet-dev (scripts/install-deps.sh)")
endif()
