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

# Everything the tool writes: atomic files, provenance, JSON, gnuplot figures,
# counterexample files, and the outputs of each command (evidence, campaign,
# experiments, tuning, falsification).
add_library(apverify_reports
  atomic_file.cc
  campaign_journal.cc
  certify_journal.cc
  tune_journal.cc
  campaign_outputs.cc
  counterexample_io.cc
  evidence_html.cc
  evidence_claims.cc
  evidence_json.cc
  evidence_junit.cc
  experiment_outputs.cc
  falsify_outputs.cc
  figures.cc
  html.cc
  history.cc
  html_page.cc
  json_report.cc
  model_outputs.cc
  plots.cc
  printf.cc
  provenance.cc
  simulation_outputs.cc
  tune_figures.cc
  tune_html.cc
  tune_outputs.cc
)
target_include_directories(apverify_reports PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_reports PUBLIC apverify_certification apverify_tuning
  nlohmann_json::nlohmann_json)
set_source_files_properties(provenance.cc PROPERTIES COMPILE_DEFINITIONS
  "APVERIFY_VERSION=\"${PROJECT_VERSION}\";APVERIFY_GIT_COMMIT=\"${APVERIFY_GIT_COMMIT}\"")
