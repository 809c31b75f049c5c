# apverify_test(NAME SOURCES a.cc b.cc LIBS lib...)
function(apverify_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gmock_main)
  target_compile_definitions(${name} PRIVATE
    APVERIFY_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
  # Labelled by executable, so that a tree can run a chosen few (the
  # sanitizer part of .ci/run: ctest -L). Under the sanitizers the tests are
  # listed when ctest runs, not at build time (listing runs the binary).
  if(APVERIFY_SANITIZE)
    set(discovery DISCOVERY_MODE PRE_TEST)
  else()
    set(discovery)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 ${discovery}
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS ${name})
endfunction()

# Replaces the global allocator with a counting one: link it only into the
# executables of allocation tests.
add_library(apverify_counting_allocator OBJECT support/counting_allocator.cc)
target_include_directories(apverify_counting_allocator PUBLIC ${CMAKE_SOURCE_DIR})

foreach(dir geometry model analysis reports verifier)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The tests that scripts/sanitize.sh --fast runs (APVERIFY_FAST_TESTS, given
# by the script) as one target: the targets given to cmake --build one by one
# are built one after another, this one in parallel.
if(APVERIFY_FAST_TESTS)
  add_custom_target(apverify_fast_tests)
  add_dependencies(apverify_fast_tests ${APVERIFY_FAST_TESTS})
endif()
