add_library(apverify_verifier
  common.cc
  model_commands.cc
  simulate_command.cc
)
target_include_directories(apverify_verifier PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_verifier PUBLIC apverify_reports apverify_model
  PRIVATE nlohmann_json::nlohmann_json)

add_executable(apverify main.cc)
target_link_libraries(apverify PRIVATE apverify_verifier CLI11::CLI11)
