# The safety laws against hand-computed cases. Links the safety library alone
# (Eigen and the proximity types): no Simbody, NLopt or Ceres.
apverify_test(safety_test SOURCES safety_test.cc LIBS apverify_safety
  apverify_counting_allocator)
