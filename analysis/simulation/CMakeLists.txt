# Closed-loop simulation: trajectories, nominal controllers, scenarios, the
# control loop, the fast plant, the simulator (both plants) and the paper's
# experiments.
add_library(apverify_simulation
  control_loop.cc
  experiments.cc
  method_block.cc
  method_switch.cc
  nominal_controller.cc
  plant.cc
  scenario.cc
  scenario_yaml.cc
  simulator.cc
  trajectory.cc
)
target_include_directories(apverify_simulation PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_simulation PUBLIC apverify_safety apverify_bounds apverify_model
  Eigen3::Eigen)
