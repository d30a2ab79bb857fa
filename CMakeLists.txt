cmake_minimum_required(VERSION 3.22)
project(grasp_planner VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the stability ranking and the benchmarks are meant to run optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRASP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRASP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GRASP_WERROR "Treat compiler warnings as errors" OFF)
option(GRASP_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; scripts/fuzz.sh)" OFF)
option(GRASP_PYTHON "Build the Python package grasp_planner (python/, docs/python.md)" ON)

add_compile_options(-Wall -Wextra)
if(GRASP_WERROR)
  add_compile_options(-Werror)
endif()

# Every dependency is a Debian 12 package (scripts/install-deps.sh); none is
# vendored or downloaded during the build.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(ccd REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(assimp 5.2 REQUIRED)
# tinyobjloader (libtinyobjloader-dev): OBJ files in-process; its header's implementation is
# compiled into geometry/obj_import.cc, so that sanitizer and fuzz builds instrument it.
find_path(TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
find_package(urdfdom REQUIRED)  # URDF hands (planner/articulated_hand.cc)
if(GRASP_PYTHON)
  # Debian's interpreter, the one python3-numpy and python3-pybind11 are installed for (a
  # pyenv or venv python3 earlier on PATH has neither), unless one is given.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 REQUIRED CONFIG)
  # The module links the static libraries into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(stability)
add_subdirectory(geometry)
add_subdirectory(planner)
add_subdirectory(apps)

if(GRASP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

if(GRASP_PYTHON)
  add_subdirectory(python)
endif()

if(GRASP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(GRASP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# `cmake --install` exports the libraries as a package: find_package(grasp_planner) gives
# grasp::planner, grasp::geometry, grasp::stability and grasp::io (tests/install builds a
# consumer). The headers go under one prefix, include/grasp_planner/ (as Eigen's go under
# include/eigen3/): a consumer writes #include <grasp_planner/planner/grasp_planner.h>.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS grasp_stability grasp_geometry grasp_planner grasp_io EXPORT grasp_plannerTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(GRASP_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/grasp_planner)
foreach(module stability geometry planner)
  install(DIRECTORY ${module}/ DESTINATION ${GRASP_INCLUDE_DIR}/${module} FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES apps/grasp_json.h apps/plan_json.h apps/mesh_report_io.h apps/file_io.h apps/report_html.h apps/plan_scene.h
        DESTINATION ${GRASP_INCLUDE_DIR}/apps)
install(TARGETS grasp-plan grasp-bench grasp-stability grasp-inspect grasp-report grasp-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(GRASP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/grasp_planner)
install(EXPORT grasp_plannerTargets NAMESPACE grasp:: DESTINATION ${GRASP_CMAKE_DIR})
configure_package_config_file(cmake/grasp_plannerConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/grasp_plannerConfig.cmake INSTALL_DESTINATION ${GRASP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/grasp_plannerConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/grasp_plannerConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/grasp_plannerConfigVersion.cmake DESTINATION ${GRASP_CMAKE_DIR})
