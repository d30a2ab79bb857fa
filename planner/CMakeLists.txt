# grasp::planner — hand model, candidate generation, FCL filtering, parallel ranking.
# The module's sources arrive with issue 4; until then this target only carries the
# dependencies, so that configuring the project proves they are installed.
add_library(grasp_planner INTERFACE)
add_library(grasp::planner ALIAS grasp_planner)
target_link_libraries(grasp_planner INTERFACE grasp::stability grasp::geometry OpenMP::OpenMP_CXX)
