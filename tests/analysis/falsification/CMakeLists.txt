# The falsifier: search space, robustness, refinement, optimizers, mutants.
apverify_test(falsifier_test SOURCES falsifier_test.cc classify_test.cc input_mapping_test.cc
  refinement_test.cc LIBS apverify_falsification)
target_compile_definitions(falsifier_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")

# Replay through the library.
apverify_test(replay_test SOURCES replay_test.cc LIBS apverify_falsification apverify_reports)
target_compile_definitions(replay_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")

# The search at one control rate (certify's rate search, tune's trade-off).
apverify_test(rate_search_test SOURCES rate_search_test.cc LIBS apverify_falsification)
target_compile_definitions(rate_search_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
