# Certification: the invariant monitor, the exact distance check, the config.
apverify_test(certification_test SOURCES certification_test.cc LIBS apverify_certification)
target_compile_definitions(certification_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")

# The verdict rule (no simulation).
apverify_test(verdict_test SOURCES verdict_test.cc LIBS apverify_certification)

# The engine's stages through the library, one at a time.
apverify_test(engine_test SOURCES engine_test.cc LIBS apverify_certification)
target_compile_definitions(engine_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")

# The continuous-time bound of d* between the ticks and its refinement.
apverify_test(distance_bound_test SOURCES distance_bound_test.cc LIBS apverify_certification)
target_compile_definitions(distance_bound_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")

# The dissipation tolerance from the integrator's error: the slider by hand,
# the monitor, the tolerance against the M545's integrators' actual error.
apverify_test(energy_error_test SOURCES energy_error_test.cc LIBS apverify_certification)
target_compile_definitions(energy_error_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")

# The universal claims' gates: mixed rates, a precondition not computed, a
# degenerate joint range, loose integrators, seed independence, A3 breaches.
apverify_test(proof_gates_test SOURCES proof_gates_test.cc LIBS apverify_certification)
target_compile_definitions(proof_gates_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
