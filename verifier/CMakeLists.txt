# The command line: main.cc (the only file that sees CLI11) and one thin file
# per command group, each calling the libraries and the reports.
add_library(apverify_verifier
  campaign_command.cc
  certify_command.cc
  certify_session.cc
  common.cc
  experiment_command.cc
  falsify_command.cc
  history_command.cc
  model_commands.cc
  nightly.cc
  precondition_command.cc
  simulate_command.cc
  task_pool.cc
  tune_command.cc
)
# MPI (Debian's OpenMPI) for distributed campaigns: only task_pool.cc sees it.
target_link_libraries(apverify_verifier PRIVATE MPI::MPI_CXX)
set_source_files_properties(experiment_command.cc certify_command.cc PROPERTIES COMPILE_DEFINITIONS
  "APVERIFY_SCENARIO_DIR=\"${CMAKE_SOURCE_DIR}/analysis/scenarios\"")
target_include_directories(apverify_verifier PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_verifier PUBLIC apverify_reports apverify_model
  nlohmann_json::nlohmann_json)

add_executable(apverify main.cc)
target_link_libraries(apverify PRIVATE apverify_verifier CLI11::CLI11)
