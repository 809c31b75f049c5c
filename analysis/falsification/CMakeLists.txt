# Falsification: the options, the search space, the dense-time robustness,
# random and NLopt searches, counterexamples, replay and campaigns. NLopt
# stays private.
add_library(apverify_falsification
  campaign.cc
  corpus.cc
  counterexample.cc
  input_mapping.cc
  nlopt_search.cc
  options.cc
  options_yaml.cc
  random_search.cc
  rate_search.cc
  replay.cc
  robustness.cc
  sampled_data_gate.cc
  trajectory_resampler.cc
  search.cc
  statistics.cc
)
target_include_directories(apverify_falsification PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_falsification PUBLIC apverify_simulation
  PRIVATE NLopt::nlopt Threads::Threads yaml-cpp)
