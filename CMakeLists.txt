cmake_minimum_required(VERSION 3.25)
project(jumpopt VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Optimal jumping trajectories for planar legged robots")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(JUMPOPT_BUILD_TESTS "Build the tests" ON)
option(JUMPOPT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(JUMPOPT_BUILD_IPOPT "Build the IPOPT solver adapter (jumpopt::ipopt)" ON)
option(JUMPOPT_BUILD_EXAMPLES "Build the example programs (examples/)" ON)
option(JUMPOPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(JUMPOPT_BUILD_PYTHON
       "Build the Python package (python/) when pybind11 and NumPy are found (needs IPOPT)" ON)
option(JUMPOPT_BUILD_FUZZERS "Build the libFuzzer harnesses (fuzz/; clang, own build dir)" OFF)
option(JUMPOPT_UNITY_CLI "Compile the CLI's command files as two unity sources (CLI11 twice)" ON)
option(JUMPOPT_TESTS_O1 "Compile the test files at -O1 in Release builds (the library keeps -O3)"
       ON)

# Warnings for our own targets only (not for consumers of the installed package).
add_library(jumpopt_warnings INTERFACE)
target_compile_options(jumpopt_warnings INTERFACE -Wall -Wextra -Wpedantic
  # Eigen's fixed-capacity storage triggers false positives at -O2 with g++ 12.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-array-bounds -Wno-stringop-overflow -Wno-restrict>)

# UBSan without three of its checks, each covered another way, which took a quarter to a third of
# the sanitized build's compile time (bench/README.md, "Build time"): null (ASan reports a null
# dereference as a SEGV with its stack), alignment (no code here casts a buffer to a wider type,
# and Eigen asserts its own alignment in this Debug build), vptr (the dynamic type at polymorphic
# calls; the usual way to get it wrong, using a freed object, is ASan's).
if(JUMPOPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr,null,alignment
                      -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The sanitized build compiles the code that only drives the library (the CLI, the reports, the
# test files) without optimization: instrumented, it still catches the same errors, and -O1 on
# its CLI11, JSON and GoogleTest templates was a third of the sanitized build's time while the
# tests spend their time in the library, which keeps the build type's -O1.
function(jumpopt_sanitized_driver target)
  if(JUMPOPT_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED)

add_subdirectory(src)
add_subdirectory(apps/jumpopt)
include(cmake/unity_cli.cmake)

if(JUMPOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(JUMPOPT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(JUMPOPT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(JUMPOPT_BUILD_PYTHON AND JUMPOPT_BUILD_IPOPT)
  add_subdirectory(python)  # the `jumpopt` Python package (docs/python.md)
endif()
if(JUMPOPT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# --- installable CMake package: find_package(jumpopt) -------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/jumpopt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(JUMPOPT_INSTALL_ROBOTSDIR ${CMAKE_INSTALL_DATADIR}/jumpopt/robots)
install(DIRECTORY robots/ DESTINATION ${JUMPOPT_INSTALL_ROBOTSDIR} FILES_MATCHING PATTERN "*.yaml")
install(EXPORT jumpoptTargets NAMESPACE jumpopt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jumpopt)
configure_package_config_file(cmake/jumpoptConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/jumpoptConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jumpopt
  PATH_VARS JUMPOPT_INSTALL_ROBOTSDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/jumpoptConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/jumpoptConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/jumpoptConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jumpopt)
