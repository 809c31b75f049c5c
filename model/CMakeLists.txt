add_library(apverify_model
  yaml_reader.cc
  description.cc
  robot_model.cc
  bounded_file.cc
  pose_util.cc
  primitive_shapes.cc
  mesh_io.cc
  mesh_ply.cc
  mesh_collada.cc
  package_path.cc
  srdf.cc
  joint_options.cc
  mass_properties.cc
  urdf_collision.cc
  urdf_import.cc
  robot_source.cc
  description_export.cc
)
target_include_directories(apverify_model PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_model PUBLIC apverify_geometry Eigen3::Eigen yaml-cpp
  PRIVATE SimTKsimbody SimTKmath SimTKcommon
          urdfdom::urdfdom_model tinyxml2::tinyxml2 assimp::assimp)
target_compile_definitions(apverify_model PRIVATE APVERIFY_DATA_DIR="${APVERIFY_DATA_DIR}")
apverify_simbody_sources(robot_model.cc)
