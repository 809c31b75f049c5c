# Certification: configs, the invariant monitor, the engine with its stages
# and the verdict.
add_library(apverify_certification
  certify_config.cc
  distance_bound.cc
  distance_bound_accelerations.cc
  energy_error.cc
  engine.cc
  invariants.cc
  rate_sweep.cc
  run_watch.cc
  stages.cc
  verdict.cc
)
target_include_directories(apverify_certification PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_certification PUBLIC apverify_falsification apverify_bounds)
# The comparison experiments' scenarios are shipped with the tool.
target_compile_definitions(apverify_certification PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
