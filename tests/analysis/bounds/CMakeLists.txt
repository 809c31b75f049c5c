# The sampled-data precondition: a slider by hand, the M545, runs' rises.
apverify_test(sampled_data_test SOURCES sampled_data_test.cc LIBS apverify_certification)
target_compile_definitions(sampled_data_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
# The interval layer checked independently: sin and cos, the Cholesky test
# and eigenvalue bounds, Taylor forms, the enclosures of M, g and J against
# RobotModel's values at 10,000 random points, widths shrinking with boxes.
apverify_test(interval_layer_test SOURCES interval_layer_test.cc
  LIBS apverify_bounds apverify_interval_flags)
target_compile_definitions(interval_layer_test PRIVATE
  APVERIFY_SHARED_ROBOTS_DIR="${CMAKE_SOURCE_DIR}/../shared/robots")
# The verified enclosures against 100,000 samples and a local ascent (the
# M545 at Table 1, an arm with a continuous joint), threads.
apverify_test(enclosures_test SOURCES enclosures_test.cc LIBS apverify_bounds)
target_compile_definitions(enclosures_test PRIVATE
  APVERIFY_SHARED_ROBOTS_DIR="${CMAKE_SOURCE_DIR}/../shared/robots")
# The sampled-data peak's terms by hand (apverify precondition).
apverify_test(precondition_breakdown_test SOURCES precondition_breakdown_test.cc
  LIBS apverify_bounds)
