# Reachability metrics and Ceres parameter tuning (small problems, a short M545 fit).
apverify_test(tuning_test SOURCES tuning_test.cc LIBS apverify_tuning apverify_certification)
target_compile_definitions(tuning_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
# The trade-off between reach and energy margin (a small M545 case, 2 threads).
apverify_test(tradeoff_test SOURCES tradeoff_test.cc LIBS apverify_tuning)
target_compile_definitions(tradeoff_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
# The fit's report data: the Jacobian at the solution, the binding limits,
# the voxels' centres.
apverify_test(fit_report_test SOURCES fit_report_test.cc LIBS apverify_tuning)
