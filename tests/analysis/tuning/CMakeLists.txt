# Reachability metrics and Ceres parameter tuning (small problems, a short M545 fit).
apverify_test(tuning_test SOURCES tuning_test.cc LIBS apverify_tuning apverify_certification)
target_compile_definitions(tuning_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
# The fit's report data: the Jacobian at the solution, the binding limits,
# the voxels' centres.
apverify_test(fit_report_test SOURCES fit_report_test.cc LIBS apverify_tuning)
