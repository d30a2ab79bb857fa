# The Python package grasp_planner (docs/python.md): the C++ extension grasp_planner._core,
# built with Debian's pybind11 against Debian's Python 3 and numpy, and the pure-Python
# layer beside it. The build tree's python/ folder is an importable package folder
# (PYTHONPATH=build/python); `cmake --install` puts it in the interpreter's dist-packages.
# NO_EXTRAS: no link-time optimisation of the thin binding layer (it made each link a
# minute longer); the planner it calls is the optimised static libraries.
pybind11_add_module(grasp_planner_core MODULE NO_EXTRAS src/core_module.cc)
set_target_properties(grasp_planner_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/grasp_planner)
# grasp::tools for the tools' child-process mesh import (load_mesh(isolated=True)).
target_link_libraries(grasp_planner_core PRIVATE grasp::tools)

set(GRASP_PYTHON_SOURCES grasp_planner/__init__.py grasp_planner/_results.py)
foreach(file ${GRASP_PYTHON_SOURCES})
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()

# Debian's interpreter looks in /usr/local/lib/python3/dist-packages for what is installed
# under /usr/local (the default prefix).
set(GRASP_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "where `cmake --install` puts the grasp_planner package, relative to the prefix")
install(TARGETS grasp_planner_core LIBRARY DESTINATION ${GRASP_PYTHON_INSTALL_DIR}/grasp_planner)
install(FILES ${GRASP_PYTHON_SOURCES} DESTINATION ${GRASP_PYTHON_INSTALL_DIR}/grasp_planner)

if(GRASP_BUILD_TESTS)
  # pytest (Debian's python3-pytest) on the package in the build tree.
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};GRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR};GRASP_BUILD_DIR=${PROJECT_BINARY_DIR}"
    TIMEOUT 900)
  # `pip install .` into a fresh venv, and `pip uninstall` (pyproject.toml, setup.py).
  add_test(NAME pip_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/pip_install_test.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR} $<TARGET_FILE:grasp-plan>)
  set_tests_properties(pip_install PROPERTIES TIMEOUT 600)
endif()
