# End-to-end tests of the command line: they run the apverify binary (the
# commands, the falsification commands, hostile input).
foreach(t cli_test falsify_cli_test hostile_cli_test)
  apverify_test(${t} SOURCES ${t}.cc LIBS apverify_model)
  target_link_libraries(${t} PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(${t} PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>"
    APVERIFY_DATA_DIR="${APVERIFY_DATA_DIR}"
    APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
  add_dependencies(${t} apverify)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR})
endforeach()

# certify and check end to end, and the report rendered in headless Chromium
# (Debian package chromium; the screenshot is kept in test-output/).
apverify_test(certify_test SOURCES certify_test.cc LIBS nlohmann_json::nlohmann_json)
target_include_directories(certify_test PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(certify_test PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>"
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios"
  APVERIFY_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
add_dependencies(certify_test apverify)

# What a run may claim: explicit parameters and their source, simulate's exit
# status, the default search preset, "assumption not met".
apverify_test(runs_cli_test SOURCES runs_cli_test.cc LIBS nlohmann_json::nlohmann_json)
target_include_directories(runs_cli_test PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(runs_cli_test PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>"
  APVERIFY_DATA_DIR="${APVERIFY_DATA_DIR}"
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
add_dependencies(runs_cli_test apverify)

# tune end to end on a small config: report.html rendered in headless Chromium
# (skipped without it), the trade-off in tune.json.
apverify_test(tune_report_test SOURCES tune_report_test.cc LIBS nlohmann_json::nlohmann_json)
target_include_directories(tune_report_test PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(tune_report_test PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>")
add_dependencies(tune_report_test apverify)

# A user's robot on the command line: URDF, SRDF and packages, model export,
# a scenario's robot: block, bad robot inputs (the test arm of tests/data).
apverify_test(robot_cli_test SOURCES robot_cli_test.cc LIBS nlohmann_json::nlohmann_json)
target_include_directories(robot_cli_test PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(robot_cli_test PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>")
add_dependencies(robot_cli_test apverify)

# The UR5 of ../shared/robots end to end (skipped when it is not there).
apverify_test(ur5_cli_test SOURCES ur5_cli_test.cc LIBS nlohmann_json::nlohmann_json)
target_include_directories(ur5_cli_test PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(ur5_cli_test PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>"
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios"
  APVERIFY_SHARED_ROBOTS_DIR="${CMAKE_SOURCE_DIR}/../shared/robots")
add_dependencies(ur5_cli_test apverify)

# Nightly campaigns: mpirun -np 3 against one process, SIGKILL/SIGTERM and
# --resume, the corpus on a mutant, the history page in headless Chromium.
apverify_test(nightly_test SOURCES nightly_test.cc LIBS nlohmann_json::nlohmann_json)
target_include_directories(nightly_test PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(nightly_test PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>"
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
add_dependencies(nightly_test apverify)

# certify killed in each stage and resumed, resumes refused, certify under
# mpirun -np 3 against one process.
apverify_test(certify_resume_test SOURCES certify_resume_test.cc LIBS nlohmann_json::nlohmann_json)
target_include_directories(certify_resume_test PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(certify_resume_test PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>"
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
add_dependencies(certify_resume_test apverify)

# tune killed in the trade-off and in the certification, resumed; a resume
# with another option refused.
apverify_test(tune_resume_test SOURCES tune_resume_test.cc LIBS nlohmann_json::nlohmann_json)
target_include_directories(tune_resume_test PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(tune_resume_test PRIVATE APVERIFY_BIN="$<TARGET_FILE:apverify>")
add_dependencies(tune_resume_test apverify)
