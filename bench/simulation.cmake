# The control tick and the closed loop on the M545.
apverify_bench(simulation_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/simulation_bench.cc
  LIBS apverify_simulation)
