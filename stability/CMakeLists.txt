# grasp::stability — the seed's 3D spring model: H^s, H^r, slip, modes, grip force.
# Depends on Eigen only, so a grasp that came from elsewhere can be analysed on its own.
add_library(grasp_stability
  contact.cc
  grasp_stiffness.cc
  modal_analysis.cc
  grip_force.cc
  grasp_analysis.cc
  grasp_quality.cc)
add_library(grasp::stability ALIAS grasp_stability)
target_include_directories(grasp_stability PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/grasp_planner> $<INSTALL_INTERFACE:include>)
set_target_properties(grasp_stability PROPERTIES EXPORT_NAME stability)
target_link_libraries(grasp_stability PUBLIC Eigen3::Eigen)
