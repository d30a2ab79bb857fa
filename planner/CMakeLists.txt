# grasp::planner — hand model, contact sites, candidate generation, collision filtering,
# parallel ranking (OpenMP).
add_library(grasp_planner
  hand_model.cc
  articulated_hand.cc
  hand_posing.cc
  contact_sites.cc
  force_balance.cc
  surface_refinement.cc
  contact_sets.cc
  rejection.cc
  object_model.cc
  placement.cc
  candidate_ranking.cc
  candidate_proposals.cc
  hand_proposals.cc
  grasp_selection.cc
  grasp_robustness.cc
  grasp_planner.cc)
add_library(grasp::planner ALIAS grasp_planner)
target_include_directories(grasp_planner PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/grasp_planner> $<INSTALL_INTERFACE:include>)
set_target_properties(grasp_planner PROPERTIES EXPORT_NAME planner)
target_link_libraries(grasp_planner PUBLIC grasp::stability grasp::geometry PRIVATE OpenMP::OpenMP_CXX ${urdfdom_LIBRARIES})
target_include_directories(grasp_planner PRIVATE ${urdfdom_INCLUDE_DIRS})
