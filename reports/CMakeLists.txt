# The commit the outputs record, read at every build (not only at configure
# time, so that a rebuilt binary never names an older commit).
set(APVERIFY_GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.h)
add_custom_target(apverify_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${APVERIFY_GIT_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake
  BYPRODUCTS ${APVERIFY_GIT_HEADER}
  COMMENT "Reading the git commit")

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
  "APVERIFY_VERSION=\"${PROJECT_VERSION}\"")
add_dependencies(apverify_reports apverify_git_commit)
target_include_directories(apverify_reports PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
