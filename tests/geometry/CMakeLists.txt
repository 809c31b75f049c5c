apverify_test(geometry_test
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/convex_piece_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/distance_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/collision_world_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/allocation_test.cc
  LIBS apverify_geometry apverify_counting_allocator)
