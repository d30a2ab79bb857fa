# grasp::geometry — mesh loading (tinyobjloader for OBJ, assimp for the rest), validation, sampling, curvature, FCL clearance.
add_library(grasp_geometry
  mesh_loader.cc
  obj_import.cc
  mesh_validation.cc
  point_grid.cc
  curvature.cc
  surface_query.cc
  surface_point_geometry.cc
  surface_sampling.cc
  mesh_subdivision.cc
  scene_export.cc
  collision_shape.cc
  clearance.cc)
add_library(grasp::geometry ALIAS grasp_geometry)
target_include_directories(grasp_geometry PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/grasp_planner> $<INSTALL_INTERFACE:include>)
set_target_properties(grasp_geometry PROPERTIES EXPORT_NAME geometry)
target_link_libraries(grasp_geometry PUBLIC Eigen3::Eigen PRIVATE assimp::assimp fcl ccd OpenMP::OpenMP_CXX)
target_include_directories(grasp_geometry PRIVATE ${TINYOBJLOADER_INCLUDE_DIR})
