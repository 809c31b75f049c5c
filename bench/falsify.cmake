# Falsification throughput on the fast plant: simulations per second per core.
apverify_bench(falsify_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/falsify_bench.cc
  LIBS apverify_falsification)
target_compile_definitions(falsify_bench PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")
