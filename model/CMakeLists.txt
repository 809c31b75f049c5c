# The proximity types the safety laws read (header only: Eigen).
add_library(apverify_proximity INTERFACE)
target_include_directories(apverify_proximity INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_proximity INTERFACE Eigen3::Eigen)

# Robot descriptions, the model (own kinematics and dynamics, the collision
# world) and the Simbody plant. Simbody stays private.
add_library(apverify_model
  yaml_reader.cc
  description.cc
  robot_model.cc
  simbody_system.cc
  simbody_plant.cc
  file_hash.cc
  pair_survey.cc
)
target_include_directories(apverify_model PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_model PUBLIC apverify_geometry apverify_proximity Eigen3::Eigen
  yaml-cpp PRIVATE SimTKsimbody SimTKmath SimTKcommon)
target_compile_definitions(apverify_model PRIVATE APVERIFY_DATA_DIR="${APVERIFY_DATA_DIR}")
apverify_simbody_sources(robot_model.cc simbody_plant.cc simbody_system.cc)
