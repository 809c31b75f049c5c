# Certification: configs, the invariant monitor, the engine and its verdict.
add_library(apverify_certification
  certify_config.cc
  invariants.cc
)
target_include_directories(apverify_certification PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_certification PUBLIC apverify_falsification)
