# grasp::geometry — mesh loading (assimp), validation, sampling, curvature, FCL clearance.
# The module's sources arrive with issue 3; until then this target only carries the
# dependencies, so that configuring the project proves they are installed.
add_library(grasp_geometry INTERFACE)
add_library(grasp::geometry ALIAS grasp_geometry)
target_include_directories(grasp_geometry INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(grasp_geometry INTERFACE Eigen3::Eigen assimp::assimp fcl ccd)
