# The safety laws AP and AP+ (paper eqs. 6-28): pure math on given inputs,
# Eigen and the model's value types (proximity, number format) only.
add_library(apverify_safety
  ap.cc
  ap_plus.cc
  safety_laws.cc
  safety_module.cc
  safety_params.cc
)
target_include_directories(apverify_safety PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_safety PUBLIC apverify_model_types Eigen3::Eigen)
