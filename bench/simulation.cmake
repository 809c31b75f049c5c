# The control tick and the closed loop on the M545.
if(TARGET apverify_analysis)
  apverify_bench(simulation_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/simulation_bench.cc
    LIBS apverify_analysis SimTKsimbody SimTKmath SimTKcommon)
  apverify_simbody_sources(${CMAKE_CURRENT_SOURCE_DIR}/simulation_bench.cc)
endif()
