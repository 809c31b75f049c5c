# Safety laws (pure math on given inputs). Add further sources to the list.
add_library(apverify_analysis
  ap.cc
  ap_plus.cc
  safety_laws.cc
  safety_module.cc
  safety_params.cc
)
target_include_directories(apverify_analysis PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_analysis PUBLIC Eigen3::Eigen)
