# The rate boundary against a campaign of the benchmark's own search at the
# slowest clean rate and 1.2 times it (issue 34): exit 0 if no run found a
# violation. A whole-command check, not a google-benchmark timing.
add_executable(rate_boundary_bench ${CMAKE_CURRENT_SOURCE_DIR}/rate_boundary_bench.cc)
target_link_libraries(rate_boundary_bench PRIVATE apverify_certification)
target_compile_definitions(rate_boundary_bench PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
