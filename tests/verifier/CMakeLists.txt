# End-to-end tests of the command line: they run the apverify binary.
apverify_test(cli_test SOURCES cli_test.cc LIBS apverify_model)
target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>"
  APVERIFY_DATA_DIR="${APVERIFY_DATA_DIR}")
add_dependencies(cli_test apverify)
target_compile_definitions(cli_test PRIVATE APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
