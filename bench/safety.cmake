# Safety-law benchmarks (AP+ Compute without the distance query).
if(TARGET apverify_analysis)
  apverify_bench(safety_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/safety_bench.cc LIBS apverify_analysis)
endif()
