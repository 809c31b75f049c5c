# Verified bounds: interval linear algebra, the model's quantities over boxes
# of configurations, the branch and bound over the joint box, and the
# sampled-data precondition built on them. Every source
# computes with model::Interval, hence -frounding-math
# (apverify_interval_flags).
add_library(apverify_bounds
  affine.cc
  affine_dynamics.cc
  box_terms.cc
  box_terms_bodies.cc
  enclosure_cache.cc
  enclosures.cc
  linalg.cc
  precondition_breakdown.cc
  sampled_data.cc
  taylor2.cc
)
target_include_directories(apverify_bounds PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_bounds PUBLIC apverify_model apverify_safety
  PRIVATE apverify_interval_flags Threads::Threads nlohmann_json::nlohmann_json)
