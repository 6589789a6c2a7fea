# One GoogleTest executable per test_*.cpp file. Files under ipopt/ also link the IPOPT adapter.
find_package(GTest REQUIRED)
find_package(Boost 1.74 REQUIRED)
include(GoogleTest)

set(JUMPOPT_LONG_TESTS test_gait_nlp test_jump_energy test_sequence_keep_out test_sequence_box)
set(JUMPOPT_MIXED_TESTS test_jump_solve test_jump_problem test_sweep test_sequence_nlp
    test_sequence_verification test_sequence_solve test_sequence_terrain
    test_sequence_goals test_sequence_slope test_sequence_flip test_sequence_normal_force
    test_sequence_motor_margin test_sequence_support test_sequence_hermite_simpson)
# Executables the sanitized stage does not build: those of long tests only (it runs no long
# test), and the browser test, whose time (19 s there) is Chromium's, which is not instrumented,
# rendering a page that the other report tests write under the sanitizers.
# The hostile-name tests run every command and Chromium twice; their escaping and readers run
# under the sanitizers in test_escape and the report tests. The MuJoCo tests' time is MuJoCo's
# (not instrumented) and the model they export is built by code test_urdf_* checks sanitized;
# test_urdf_solve and test_mat_cli run whole CLI solves whose code paths the trajopt and
# test_mat_files tests run sanitized. Left out to keep CI's time (about 40 s of compiling each).
set(JUMPOPT_UNSANITIZED_TESTS ${JUMPOPT_LONG_TESTS} test_report_browser test_hostile_names
    test_hostile_result_files test_mujoco_model test_mujoco_replay test_urdf_solve test_mat_cli)

function(jumpopt_add_test_file source)
  get_filename_component(name ${source} NAME_WE)
  if(JUMPOPT_SANITIZE AND name IN_LIST JUMPOPT_UNSANITIZED_TESTS)
    return()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE jumpopt::core GTest::gtest_main Boost::headers jumpopt_warnings ${ARGN})
  jumpopt_sanitized_driver(${name})
  # Release: the test files at -O1 (JUMPOPT_TESTS_O1). Their run time is in the library, which
  # keeps -O3, and -O1 compiled three of the heaviest in 0.64 of -O3's CPU (bench/README.md,
  # "Build time (CI)"). Without -ffast-math, and with no FMA in the x86-64 baseline to contract
  # into, both levels compute the same floating-point results.
  if(JUMPOPT_TESTS_O1 AND NOT JUMPOPT_SANITIZE)
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
  target_compile_definitions(${name} PRIVATE
    JUMPOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" JUMPOPT_CLI="$<TARGET_FILE:jumpopt>")
  # Tests that solve NLPs for tens of seconds carry the label "long": the sanitized stage of
  # scripts/test.sh skips them (10x slower there: 150 s for one), the Release stage runs them.
  # Their code paths run under the sanitizers in the short tests (derivatives, solves, sweeps).
  if(name IN_LIST JUMPOPT_LONG_TESTS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long)
  elseif(name IN_LIST JUMPOPT_MIXED_TESTS)
    # Executables with a few long tests among short ones: suites named *Long get the label.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Long.*")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "*Long.*" PROPERTIES LABELS long)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

file(GLOB core_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${core_tests})
  if(source MATCHES "/test_(report|urdf|mujoco|mat_|hostile|kkt_)[^/]*\\.cpp$")
    continue()  # below: they link the report, the URDF, the MuJoCo, the .mat or the KKT library
  endif()
  jumpopt_add_test_file(${source})
endforeach()

# The report tests (test_report*.cpp): the report library, fixtures in report/, and headless
# Chromium for the page (Debian's chromium; scripts/setup.sh installs it).
find_program(JUMPOPT_CHROMIUM NAMES chromium chromium-browser)
# The hostile-name tests (test_hostile*.cpp, issue 24) check reports the same way.
file(GLOB report_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_report*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile*.cpp)
foreach(source ${report_tests})
  jumpopt_add_test_file(${source} jumpopt::report)
  get_filename_component(name ${source} NAME_WE)
  if(NOT TARGET ${name})
    continue()
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    JUMPOPT_CHROMIUM="$<IF:$<BOOL:${JUMPOPT_CHROMIUM}>,${JUMPOPT_CHROMIUM},>")
endforeach()

# The URDF tests (test_urdf*.cpp): jumpopt::urdf, fixtures in data/urdf/; test_urdf_solve runs
# the optimizer, so it needs the IPOPT adapter.
file(GLOB urdf_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_urdf*.cpp)
foreach(source ${urdf_tests})
  get_filename_component(name ${source} NAME_WE)
  if(name STREQUAL "test_urdf_solve")
    if(JUMPOPT_BUILD_IPOPT)
      jumpopt_add_test_file(${source} jumpopt::urdf jumpopt::trajopt)
    endif()
  else()
    jumpopt_add_test_file(${source} jumpopt::urdf)
  endif()
endforeach()

# The MuJoCo tests (test_mujoco_*.cpp): jumpopt::mujoco, when it is built (src/CMakeLists.txt).
if(TARGET jumpopt::mujoco)
  file(GLOB mujoco_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_mujoco_*.cpp)
  foreach(source ${mujoco_tests})
    jumpopt_add_test_file(${source} jumpopt::mujoco)
  endforeach()
endif()

# The .mat tests (test_mat_*.cpp): jumpopt::mat and matio to read the files back, when the
# writer is built (src/CMakeLists.txt); test_mat_cli runs the CLI. mat/test_mat_scipy.py reads
# the CLI's .mat files with scipy.io.loadmat (Debian python3-scipy), under Debian's python3: the
# pyenv python3 first on PATH has no scipy. It exits 77 (skipped, with its reason) without scipy.
if(TARGET jumpopt::mat)
  file(GLOB mat_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_mat_*.cpp)
  foreach(source ${mat_tests})
    jumpopt_add_test_file(${source} jumpopt::mat PkgConfig::MATIO)
    get_filename_component(name ${source} NAME_WE)
    if(TARGET ${name})
      target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    endif()
  endforeach()
  add_test(NAME mat_scipy_loadmat
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mat/test_mat_scipy.py
      --cli $<TARGET_FILE:jumpopt> --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/mat_scipy)
  set_tests_properties(mat_scipy_loadmat PROPERTIES SKIP_RETURN_CODE 77)
endif()

if(JUMPOPT_BUILD_IPOPT)
  # The knot solver's tests (test_kkt_*.cpp): its MA27 entry points and the library behind them.
  file(GLOB kkt_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_kkt_*.cpp)
  foreach(source ${kkt_tests})
    jumpopt_add_test_file(${source} jumpopt::kkt jumpopt::ipopt jumpopt::trajopt)
  endforeach()
  file(GLOB ipopt_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ipopt/test_*.cpp)
  foreach(source ${ipopt_tests})
    jumpopt_add_test_file(${source} jumpopt::ipopt)
  endforeach()
  # The adapter's process settings (src/solve/ipopt/ipopt_process.hpp, blas_dispatch.hpp) are
  # internal to it.
  foreach(name test_ipopt_adapter test_blas_dispatch)
    if(TARGET ${name})
      target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/solve/ipopt)
    endif()
  endforeach()
  file(GLOB trajopt_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/trajopt/test_*.cpp)
  foreach(source ${trajopt_tests})
    jumpopt_add_test_file(${source} jumpopt::trajopt)
  endforeach()
  if(TARGET test_sequence_solve)  # it writes a sequence's report too
    target_link_libraries(test_sequence_solve PRIVATE jumpopt::report)
  endif()
  if(TARGET test_sequence_ground)  # it draws a sequence's ground in its report
    target_link_libraries(test_sequence_ground PRIVATE jumpopt::report)
  endif()
endif()

# Packaging: install this build tree into a fresh prefix and build tests/consumer against it with
# find_package(jumpopt). See tests/consumer/run_consumer_test.cmake. Not in the sanitized build:
# what it checks (the installed files and the package configuration) is the same there.
if(NOT JUMPOPT_SANITIZE)
  add_test(NAME install_and_find_package
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_BINARY_DIR} -DCONFIG=$<CONFIG>
      -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)
endif()
