# Workspace-reachability metrics, the Ceres fit of AP+ parameters, the tune
# config and the tuning run. Ceres stays private.
add_library(apverify_tuning
  fit.cc
  fit_rules.cc
  params_yaml.cc
  reachability.cc
  tradeoff.cc
  tune_config.cc
  tune_run.cc
)
target_include_directories(apverify_tuning PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_tuning PUBLIC apverify_falsification
  PRIVATE Ceres::ceres Threads::Threads)
