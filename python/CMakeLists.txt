# The `jumpopt` Python package: a pybind11 extension (_jumpopt, the bindings in src/, one file
# per topic) under a pure-Python package (jumpopt/), laid out in the build tree as it is
# installed, so that PYTHONPATH=build/python imports it:
#   build/python/jumpopt/__init__.py, ..., build/python/jumpopt/_jumpopt.cpython-*.so
# Installed into PREFIX/${JUMPOPT_PYTHON_INSTALL_DIR}/jumpopt.

# Debian's interpreter is the one with NumPy and the headers; a pyenv or virtualenv Python
# first on PATH (as on these machines) has neither, so prefer it unless told otherwise.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND AND Python3_NumPy_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(NOT (Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND))
  message(STATUS "jumpopt: Python 3 with NumPy or pybind11 not found: no Python package "
                 "(scripts/setup.sh installs python3-dev, python3-numpy and pybind11-dev)")
  return()
endif()
message(STATUS "jumpopt: Python package for ${Python3_EXECUTABLE} (${Python3_VERSION})")

# The extension is a shared object, so the static libraries it links must be position
# independent (Debian's default PIE code is not: it cannot go into a shared object).
set_target_properties(jumpopt_core jumpopt_ipopt jumpopt_trajopt jumpopt_report
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)  # CMAKE_INSTALL_LIBDIR, before the top level includes it
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/jumpopt)
pybind11_add_module(jumpopt_python MODULE NO_EXTRAS
  src/module.cpp   # the module, the exceptions and their translation
  src/model.cpp    # Robot: the model and its dynamics
  src/task.cpp     # task files and their changes
  src/solve.cpp    # the verified solve and its result
  src/sequence.cpp # the solve of a contact sequence and its plan
  src/study.cpp    # simulate, search, sweep
  src/design_study.cpp  # design studies over several parameters
  src/files.cpp    # result folders and the report
)
set_target_properties(jumpopt_python PROPERTIES OUTPUT_NAME _jumpopt
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_include_directories(jumpopt_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(jumpopt_python PRIVATE jumpopt::core jumpopt::trajopt jumpopt::report
  yaml-cpp fmt::fmt jumpopt_warnings)

# The pure-Python part, copied beside the extension at build time.
file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/jumpopt/*.py)
foreach(source ${python_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(TARGET jumpopt_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name})
endforeach()
set_property(TARGET jumpopt_python APPEND PROPERTY LINK_DEPENDS ${python_sources})

set(JUMPOPT_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
    CACHE STRING "Where `cmake --install` puts the jumpopt Python package, under the prefix")
install(TARGETS jumpopt_python OPTIONAL
        LIBRARY DESTINATION ${JUMPOPT_PYTHON_INSTALL_DIR}/jumpopt)
install(FILES ${python_sources} DESTINATION ${JUMPOPT_PYTHON_INSTALL_DIR}/jumpopt)

# The pytest suite (python/tests/), one CTest test per test file so that ctest -j spreads them.
if(JUMPOPT_BUILD_TESTS)
  # The package from the build tree, the CLI to compare with, figures without a display, and no
  # __pycache__ written into the source tree.
  set(python_test_environment
    PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
    JUMPOPT_CLI=$<TARGET_FILE:jumpopt>
    JUMPOPT_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    MPLBACKEND=Agg
    PYTHONDONTWRITEBYTECODE=1)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test ${python_tests})
    get_filename_component(name ${test} NAME_WE)
    # Each file its own --basetemp: pytest's default, /tmp/pytest-of-USER/, is shared by the
    # sessions ctest -j runs at once, and one session's clean-up of the numbered folders there
    # races another's creation of them (a test failed in its fixtures' set-up in 0.8 s).
    add_test(NAME python_${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
        --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest_tmp_${name} ${test}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${python_test_environment}")
  endforeach()
  add_test(NAME python_install_and_import
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
      -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_test -DPYTHON=${Python3_EXECUTABLE}
      -DPACKAGE_DIR=${JUMPOPT_PYTHON_INSTALL_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_and_import.cmake)
endif()
