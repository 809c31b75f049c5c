add_library(apverify_geometry
  convex_piece.cc
  fast_distance.cc
  exact_distance.cc
  collision_world.cc
)
target_include_directories(apverify_geometry PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_geometry PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL fcl)
# CGAL's exact QP solver is about 3x faster without its internal assertions.
target_compile_definitions(apverify_geometry PRIVATE $<$<CONFIG:Release>:CGAL_QP_NO_ASSERTIONS>)
