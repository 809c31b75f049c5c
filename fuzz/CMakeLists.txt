# libFuzzer targets, one per loader (APVERIFY_FUZZ=ON, clang). Each links the
# library of its loader; the seed corpora and dictionaries are made and run by
# scripts/fuzz.sh (docs/hardening.md).
function(apverify_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_link_libraries(${name}_fuzzer PRIVATE ${F_LIBS})
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name}_fuzzer PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${name}_fuzzer PRIVATE
    APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
endfunction()

apverify_fuzzer(robot_yaml LIBS apverify_model)
apverify_fuzzer(urdf LIBS apverify_model)
apverify_fuzzer(mesh LIBS apverify_model)
apverify_fuzzer(scenario LIBS apverify_simulation)
apverify_fuzzer(certify_config LIBS apverify_certification)
apverify_fuzzer(tune_config LIBS apverify_tuning)
apverify_fuzzer(counterexample LIBS apverify_reports)
add_custom_target(apverify_fuzzers DEPENDS robot_yaml_fuzzer urdf_fuzzer mesh_fuzzer
  scenario_fuzzer certify_config_fuzzer tune_config_fuzzer counterexample_fuzzer)
