find_package(Git QUIET)
set(APVERIFY_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE commit
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND commit)
    set(APVERIFY_GIT_COMMIT "${commit}")
  endif()
endif()

add_library(apverify_reports
  atomic_file.cc
  plots.cc
  provenance.cc
  json_report.cc
  counterexample.cc
  evidence.cc
)
target_include_directories(apverify_reports PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_reports PUBLIC apverify_certification apverify_tuning nlohmann_json::nlohmann_json)
set_source_files_properties(provenance.cc PROPERTIES COMPILE_DEFINITIONS
  "APVERIFY_VERSION=\"${PROJECT_VERSION}\";APVERIFY_GIT_COMMIT=\"${APVERIFY_GIT_COMMIT}\"")
