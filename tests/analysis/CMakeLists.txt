apverify_test(safety_test SOURCES safety_test.cc LIBS apverify_analysis)
