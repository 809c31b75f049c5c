# Trajectories, nominal controllers (on the M545 model) and the scenario
# loader. controller_test.cc replaces the global operator new and malloc with
# a counting allocator: it must stay the only file of this executable that
# does.
apverify_test(scenario_test
  SOURCES trajectory_test.cc controller_test.cc scenario_test.cc scenario_limits_test.cc
  LIBS apverify_simulation apverify_counting_allocator)
target_compile_definitions(scenario_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")

# Closed-loop simulation of the M545 (Simbody plant).
apverify_test(simulator_test SOURCES simulator_test.cc LIBS apverify_simulation)

# The fast plant against hand-computed cases and the Simbody plant; its
# integration allocates nothing (counting allocator: the only file here).
apverify_test(plant_test SOURCES plant_test.cc LIBS apverify_simulation
  apverify_counting_allocator)

# The control tick allocates nothing (counting allocator: its own executable).
apverify_test(tick_alloc_test SOURCES tick_alloc_test.cc LIBS apverify_simulation
  apverify_counting_allocator)

# The paper's three experiments, AP against AP+, on the shipped scenarios.
apverify_test(experiments_test SOURCES experiments_test.cc LIBS apverify_simulation)
target_compile_definitions(experiments_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
