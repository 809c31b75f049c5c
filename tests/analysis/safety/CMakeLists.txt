# The safety laws against hand-computed cases and their invariants over seeded
# random states. Links the safety library alone (Eigen and the proximity
# types): no Simbody, NLopt or Ceres.
apverify_test(safety_test
  SOURCES safety_laws_test.cc modules_test.cc params_test.cc invariants_test.cc
    failsafe_test.cc
  LIBS apverify_safety apverify_counting_allocator)
