# Workspace-reachability metrics and the Ceres fit of AP+ parameters. Ceres
# stays private.
add_library(apverify_tuning
  reachability.cc
  tuning.cc
)
target_include_directories(apverify_tuning PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_tuning PUBLIC apverify_falsification
  PRIVATE Ceres::ceres Threads::Threads)
