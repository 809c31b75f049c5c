apverify_bench(geometry_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/geometry_bench.cc LIBS apverify_geometry)
