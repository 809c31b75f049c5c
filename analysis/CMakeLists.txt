# Safety laws (pure math on given inputs), nominal controllers, reference
# trajectories, the scenario loader and the closed-loop simulator. Add further sources to the list.
add_library(apverify_analysis
  ap.cc
  ap_plus.cc
  certify_config.cc
  control_loop.cc
  experiments.cc
  method_block.cc
  falsifier.cc
  invariants.cc
  nominal_controller.cc
  plant.cc
  reachability.cc
  safety_laws.cc
  safety_module.cc
  safety_params.cc
  scenario.cc
  simulator.cc
  trajectory.cc
  tuning.cc
)
target_include_directories(apverify_analysis PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_analysis PUBLIC apverify_model Eigen3::Eigen
  PRIVATE SimTKsimbody SimTKmath SimTKcommon NLopt::nlopt)
apverify_simbody_sources(simulator.cc)
# Parameter tuning (tuning.cc) solves with Ceres.
target_link_libraries(apverify_analysis PRIVATE Ceres::ceres)
