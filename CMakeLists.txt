cmake_minimum_required(VERSION 3.20)
project(apverify VERSION 0.1.0 LANGUAGES CXX)

# Simbody 3.7's headers do not compile as C++20.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(APVERIFY_BUILD_TESTS "Build the tests" ON)
option(APVERIFY_BUILD_BENCH "Build the benchmarks" ON)
# Hardening (docs/hardening.md): AddressSanitizer + UndefinedBehaviorSanitizer
# over the project's code, and the libFuzzer targets of fuzz/ (clang only;
# they need the sanitizers too).
option(APVERIFY_SANITIZE "Build with ASan and UBSan (tests run with detect_leaks=1)" OFF)
option(APVERIFY_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies APVERIFY_SANITIZE)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Simbody REQUIRED)
find_package(CGAL REQUIRED)
find_package(fcl REQUIRED)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Robot import: URDF (urdfdom), SRDF and package.xml (tinyxml2), COLLADA meshes (assimp).
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(assimp REQUIRED)
find_package(Threads REQUIRED)
# Distributed campaigns (mpirun apverify campaign): the C API of OpenMPI
# (libopenmpi-dev), not its deprecated C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

if(APVERIFY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "APVERIFY_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(APVERIFY_SANITIZE ON)
  # Coverage for the fuzzer in every object of the project; the targets link
  # -fsanitize=fuzzer themselves (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(APVERIFY_SANITIZE)
  # Recoverable UBSan so that tests/sanitizer/ubsan.supp can silence a
  # dependency's finding; UBSAN_OPTIONS=halt_on_error=1 (scripts/sanitize.sh)
  # makes every other one fatal. float-cast-overflow: GCC leaves it out of
  # -fsanitize=undefined.
  set(APVERIFY_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow
      -fno-omit-frame-pointer)
  add_compile_options(${APVERIFY_SANITIZER_FLAGS} -g)
  add_link_options(${APVERIFY_SANITIZER_FLAGS})
endif()

# Debian builds Simbody 3.7 without NDEBUG, and some of its inline classes
# (SimTK::CacheEntryInfo) change layout with NDEBUG: a translation unit that
# includes Simbody's headers must be compiled without NDEBUG too, or the
# program crashes in realizeTopology(). Mark such sources with this.
function(apverify_simbody_sources)
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    PROPERTIES COMPILE_OPTIONS "-UNDEBUG")
endfunction()

# Where the shipped robot descriptions and scenarios live, so the tool finds
# them from the build tree without reading anything outside the repository.
set(APVERIFY_DATA_DIR "${CMAKE_SOURCE_DIR}/model/data")

# Dependencies point one way: geometry <- model <- analysis (safety <- simulation <-
# falsification <- tuning, certification) <- reports <- verifier.
foreach(dir geometry model analysis reports verifier)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(APVERIFY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(APVERIFY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(APVERIFY_FUZZ)
  add_subdirectory(fuzz)
endif()
