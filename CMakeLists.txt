cmake_minimum_required(VERSION 3.25)
project(gearopt VERSION 0.1.0 LANGUAGES CXX)

# gearopt: micro-geometry optimisation of spur gears for low static transmission error.
# Layout: one folder per pipeline stage, mirrored in include/gearopt/, src/ and tests/:
#   geometry -> fem -> contact -> optimize -> reliability, dynamics; io/ for files; app/ for the CLI.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GEAROPT_BUILD_TESTS "Build the Catch2 tests" ON)
option(GEAROPT_BUILD_BENCHMARKS "Build the benchmarks (always Release flags)" ON)
option(GEAROPT_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)
# Unity build: the sources of a target are compiled in a few batches, so the heavy headers (Eigen,
# toml++, nlohmann-json, CLI11, Catch2) are parsed a few times instead of once per file. It roughly
# halves a clean build on 2 cores; turn it off to compile file by file (e.g. while editing one file).
option(GEAROPT_UNITY_BUILD "Compile each target in a few unity batches" ON)
set(CMAKE_UNITY_BUILD ${GEAROPT_UNITY_BUILD})

# ---- dependencies: Debian 12 packages only (scripts/install-deps.sh) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
include(cmake/gearoptLinkDependencies.cmake)  # NLopt, FFTW3, toml++, CHOLMOD (also read by the installed package)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Pagmo QUIET)   # optional: benchmark peers only

add_library(gearopt_warnings INTERFACE)
target_compile_options(gearopt_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(GEAROPT_WARNINGS_AS_ERRORS)
  target_compile_options(gearopt_warnings INTERFACE -Werror)
endif()

# ---- the library: all numerical code and file I/O, no CLI ----
file(GLOB_RECURSE GEAROPT_LIB_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/geometry/*.cpp ${PROJECT_SOURCE_DIR}/src/fem/*.cpp
     ${PROJECT_SOURCE_DIR}/src/contact/*.cpp ${PROJECT_SOURCE_DIR}/src/optimize/*.cpp
     ${PROJECT_SOURCE_DIR}/src/design/*.cpp
     ${PROJECT_SOURCE_DIR}/src/reliability/*.cpp ${PROJECT_SOURCE_DIR}/src/dynamics/*.cpp
     ${PROJECT_SOURCE_DIR}/src/io/*.cpp ${PROJECT_SOURCE_DIR}/src/common/*.cpp)
# The hash of the code that computes the FE compliance (fem, the geometry it meshes, the shared
# error types), regenerated at build time: part of the compliance cache key, so no code change can
# reuse a compliance computed by older code.
file(GLOB GEAROPT_COMPLIANCE_CODE CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/fem/* ${PROJECT_SOURCE_DIR}/include/gearopt/fem/*
     ${PROJECT_SOURCE_DIR}/src/geometry/* ${PROJECT_SOURCE_DIR}/include/gearopt/geometry/*
     ${PROJECT_SOURCE_DIR}/include/gearopt/common/*)
set(GEAROPT_CODE_HASH_HEADER ${PROJECT_BINARY_DIR}/generated/gearopt/fem/compliance_code_hash.hpp)
add_custom_command(OUTPUT ${GEAROPT_CODE_HASH_HEADER}
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} "-DFILES=${GEAROPT_COMPLIANCE_CODE}"
          -DOUT=${GEAROPT_CODE_HASH_HEADER} -P ${PROJECT_SOURCE_DIR}/cmake/hash_sources.cmake
  DEPENDS ${GEAROPT_COMPLIANCE_CODE} ${PROJECT_SOURCE_DIR}/cmake/hash_sources.cmake
  COMMENT "Hashing the FE compliance code" VERBATIM)
# Its own target too, so a configured tree can make it without building the library (scripts/check_standalone.sh).
add_custom_target(gearopt_code_hash DEPENDS ${GEAROPT_CODE_HASH_HEADER})
add_library(gearopt_lib STATIC ${GEAROPT_LIB_SOURCES} ${GEAROPT_CODE_HASH_HEADER})
set_target_properties(gearopt_lib PROPERTIES UNITY_BUILD_BATCH_SIZE 16)  # 4 batches up to 64 files: both cores busy, each header parsed 4 times
target_include_directories(gearopt_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                           PRIVATE ${PROJECT_BINARY_DIR}/generated)
# toml++ and nlohmann-json are PRIVATE: no header under include/ includes them (the TOML reader is
# src/io/toml_reader.hpp, the JSON builders src/io/json_reports.hpp), so a user of the library never
# parses them. The app and the tests reach src/io/json_reports.hpp through ${PROJECT_SOURCE_DIR}/src.
# The private libraries stay in the installed package's link interface (a static library's user links
# them); the header-only ones and the warning flags are for this build only.
target_link_libraries(gearopt_lib
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:gearopt_warnings>
          tomlplusplus::tomlplusplus PkgConfig::NLOPT_CXX PkgConfig::FFTW3 gearopt::cholmod)
target_compile_definitions(gearopt_lib PUBLIC GEAROPT_VERSION="${PROJECT_VERSION}")
# Users of the installed package see it as gearopt::gearopt; the alias lets a project that adds this
# tree with add_subdirectory use the same name.
set_target_properties(gearopt_lib PROPERTIES EXPORT_NAME gearopt OUTPUT_NAME gearopt)  # libgearopt.a
add_library(gearopt::gearopt ALIAS gearopt_lib)

# ---- the benchmark harness: the bench methods (with the optional pagmo2 peers), the statistics of the
# traces and their reports; a library of its own on top of gearopt_lib, used by the app and the tests ----
file(GLOB GEAROPT_BENCH_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/bench/*.cpp)
add_library(gearopt_bench STATIC ${GEAROPT_BENCH_LIB_SOURCES})
target_link_libraries(gearopt_bench PUBLIC gearopt_lib
  PRIVATE nlohmann_json::nlohmann_json gearopt_warnings PkgConfig::NLOPT_CXX)
target_include_directories(gearopt_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)  # io/shard_json.hpp (private)
if(Pagmo_FOUND)
  target_link_libraries(gearopt_bench PRIVATE Pagmo::pagmo)
  target_compile_definitions(gearopt_bench PRIVATE GEAROPT_HAVE_PAGMO=1)
endif()

# ---- the executable: CLI11, one file per subcommand ----
file(GLOB GEAROPT_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/app/*.cpp)
add_executable(gearopt ${GEAROPT_APP_SOURCES})
target_link_libraries(gearopt PRIVATE gearopt_bench gearopt_lib CLI11::CLI11 nlohmann_json::nlohmann_json gearopt_warnings)
target_include_directories(gearopt PRIVATE ${PROJECT_SOURCE_DIR}/src)

# ---- tests: one Catch2 executable for every stage; Catch2 tags become CTest labels ----
if(GEAROPT_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2.13 REQUIRED)
  set(CMAKE_WARN_DEPRECATED OFF)  # ParseAndAddCatchTests is deprecated, but it is the one that sets labels
  include(ParseAndAddCatchTests)
  set(PARSE_CATCH_TESTS_ADD_TO_CONFIGURE_DEPENDS ON)  # re-read the test names when a test file changes
  # One batch per stage folder: the files of a stage share their using-declarations, other stages' do not
  # leak into them.
  set(GEAROPT_TEST_SOURCES "")
  # tests/common (the shared helpers' own tests: a few small files) joins the geometry batch: a batch of its
  # own would parse Catch2 and the headers once more for little code.
  foreach(stage common geometry fem contact optimize design reliability dynamics io bench app)
    file(GLOB stage_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${stage}/*.cpp)
    set(group ${stage})
    if(stage STREQUAL "common")
      set(group geometry)
    endif()
    set_source_files_properties(${stage_tests} PROPERTIES UNITY_GROUP ${group})
    list(APPEND GEAROPT_TEST_SOURCES ${stage_tests})
  endforeach()
  add_executable(gearopt_tests tests/catch_main.cpp ${GEAROPT_TEST_SOURCES})
  # CATCH_CONFIG_MAIN must precede the first include of catch.hpp, so the main stays out of the batches.
  set_source_files_properties(tests/catch_main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  set_target_properties(gearopt_tests PROPERTIES UNITY_BUILD_MODE GROUP)
  target_link_libraries(gearopt_tests PRIVATE gearopt_bench gearopt_lib Catch2::Catch2 nlohmann_json::nlohmann_json gearopt_warnings)
  target_include_directories(gearopt_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(gearopt_tests PRIVATE
    GEAROPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GEAROPT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    GEAROPT_BINARY="$<TARGET_FILE:gearopt>")
  add_dependencies(gearopt_tests gearopt)
  ParseAndAddCatchTests(gearopt_tests)
  # Every test process (and the gearopt runs it starts) uses this build tree's own compliance cache,
  # never the user's: a test can neither reuse nor clobber a compliance of another build.
  # The layout rules of the tree (scripts/check_layout.py): no include cycle between rooms, headers and
  # sources share names, the benchmark harness in its own room.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME layout COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layout.py)
  set_tests_properties(layout PROPERTIES LABELS layout)
  # The closed-form references the tests use, evaluated independently of gearopt (tests/reference/).
  add_test(NAME closed_forms COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/reference/closed_forms.py)
  set_tests_properties(closed_forms PROPERTIES LABELS reference)
  # Every reference to a section of docs/theory.md and every link of the documents resolves.
  add_test(NAME references COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_references.py)
  set_tests_properties(references PROPERTIES LABELS docs)
  # A sharded bench run by a real engine (GNU parallel, else xargs -P 2), merged and compared with the
  # unsharded run (scripts/check_shards.sh; slow tier: a few seconds once the compliance is cached).
  add_test(NAME shard_engine COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_shards.sh $<TARGET_FILE:gearopt>)
  set_tests_properties(shard_engine PROPERTIES LABELS "slow;engine")
  get_property(GEAROPT_ALL_TESTS DIRECTORY PROPERTY TESTS)
  set_tests_properties(${GEAROPT_ALL_TESTS} PROPERTIES ENVIRONMENT "GEAROPT_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache")
endif()

# ---- benchmarks: built with Release optimisation, never run by CI ----
if(GEAROPT_BUILD_BENCHMARKS)
  file(GLOB GEAROPT_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/benchmarks/*.cpp)
  foreach(src ${GEAROPT_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE gearopt_lib gearopt_warnings)
    target_compile_options(${name} PRIVATE -O3)
  endforeach()
endif()

# ---- install: `cmake --install build/release --prefix P` puts the library, its public headers, the
# executable and the CMake package (find_package(gearopt), target gearopt::gearopt) under P. The benchmark
# harness (gearopt_bench, include/gearopt/bench) is not installed: it compares optimizers for the
# `gearopt bench` command, and would make every user of the package find pagmo2, Boost and TBB. ----
include(CMakePackageConfigHelpers)
set(GEAROPT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gearopt)
install(TARGETS gearopt_lib EXPORT gearoptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS gearopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/gearopt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN bench EXCLUDE)
install(EXPORT gearoptTargets NAMESPACE gearopt:: DESTINATION ${GEAROPT_CMAKE_DIR})
configure_package_config_file(cmake/gearoptConfig.cmake.in ${PROJECT_BINARY_DIR}/gearoptConfig.cmake
                              INSTALL_DESTINATION ${GEAROPT_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gearoptConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gearoptConfig.cmake ${PROJECT_BINARY_DIR}/gearoptConfigVersion.cmake
              cmake/gearoptLinkDependencies.cmake DESTINATION ${GEAROPT_CMAKE_DIR})
