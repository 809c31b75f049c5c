# Safety-law benchmarks (AP+ Compute without the distance query).
apverify_bench(safety_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/safety_bench.cc LIBS apverify_safety)
