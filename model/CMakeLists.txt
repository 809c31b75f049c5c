# The value types the safety laws read (header only, Eigen): proximity.h and
# number_format.h.
add_library(apverify_model_types INTERFACE)
target_include_directories(apverify_model_types INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_model_types INTERFACE Eigen3::Eigen)

# Robot descriptions (the project's YAML, URDF with SRDF, meshes, packages,
# export), the model (own kinematics and dynamics, the collision world) and
# the Simbody plant. Simbody, urdfdom, tinyxml2 and assimp stay private.
add_library(apverify_model
  bounded_file.cc
  description.cc
  description_export.cc
  file_hash.cc
  joint_options.cc
  mass_properties.cc
  mesh_collada.cc
  mesh_io.cc
  mesh_ply.cc
  package_path.cc
  robot_block.cc
  pair_survey.cc
  pose_util.cc
  primitive_shapes.cc
  chain_dynamics.cc
  frame_dynamics.cc
  interval.cc
  robot_dynamics.cc
  robot_forward_dynamics.cc
  robot_model.cc
  robot_source.cc
  simbody_plant.cc
  simbody_system.cc
  srdf.cc
  urdf_collision.cc
  urdf_inertial.cc
  urdf_import.cc
  urdf_xml_check.cc
  yaml_reader.cc
)
target_include_directories(apverify_model PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_model PUBLIC apverify_geometry apverify_model_types Eigen3::Eigen
  yaml-cpp
  PRIVATE SimTKsimbody SimTKmath SimTKcommon
          urdfdom::urdfdom_model tinyxml2::tinyxml2 assimp::assimp mpfr gmp)
target_compile_definitions(apverify_model PRIVATE APVERIFY_DATA_DIR="${APVERIFY_DATA_DIR}")
apverify_simbody_sources(robot_model.cc simbody_plant.cc simbody_system.cc)
# Every translation unit that computes with model::Interval (CGAL's
# Interval_nt) needs -frounding-math under GCC: its inline operations round
# outward only if the compiler does not fold them in round-to-nearest. Link
# this to a target whose sources use it (analysis/bounds, the tests).
add_library(apverify_interval_flags INTERFACE)
target_compile_options(apverify_interval_flags INTERFACE -frounding-math)
set_source_files_properties(frame_dynamics.cc interval.cc PROPERTIES COMPILE_OPTIONS -frounding-math)
