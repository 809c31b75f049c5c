apverify_test(model_test
  SOURCES robot_model_test.cc description_test.cc
  LIBS apverify_model SimTKsimbody SimTKmath SimTKcommon)
target_compile_definitions(model_test PRIVATE APVERIFY_DATA_DIR="${APVERIFY_DATA_DIR}")
apverify_simbody_sources(robot_model_test.cc)
