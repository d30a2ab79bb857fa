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

# grasp::trial — trials of a grasp in a physics engine (Bullet 3.24, double precision; issue
# 15, the engine chosen by bench/engine_concavity.cc). A library of its own so that
# grasp::stability keeps depending on Eigen only; this one also needs the mesh (grasp::geometry).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)
add_library(grasp_trial grasp_trial.cc)
add_library(grasp::trial ALIAS grasp_trial)
target_include_directories(grasp_trial SYSTEM PRIVATE ${BULLET64_INCLUDE_DIRS})
target_compile_options(grasp_trial PRIVATE ${BULLET64_CFLAGS_OTHER})
target_link_libraries(grasp_trial PUBLIC grasp::stability grasp::geometry PRIVATE ${BULLET64_LINK_LIBRARIES})
