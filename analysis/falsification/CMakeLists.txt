# Falsification: the search space, the dense-time robustness, random and
# NLopt searches, counterexamples. NLopt stays private.
add_library(apverify_falsification
  falsifier.cc
)
target_include_directories(apverify_falsification PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(apverify_falsification PUBLIC apverify_simulation
  PRIVATE NLopt::nlopt Threads::Threads)
