# CTest python_install_and_import: installs the build tree into a fresh prefix and imports the
# installed package from there, away from the build tree (the README's "installed under the
# prefix"). Arguments: -DBUILD_DIR= -DPREFIX= -DPYTHON= -DPACKAGE_DIR= (under the prefix).
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                RESULT_VARIABLE installed OUTPUT_QUIET)
if(NOT installed EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${installed})")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH PYTHONPATH=${PREFIX}/${PACKAGE_DIR}
          ${PYTHON} -c "import jumpopt; assert jumpopt.__file__.startswith('${PREFIX}'), jumpopt.__file__; print(jumpopt.__file__, jumpopt.Robot.load('${PREFIX}/share/jumpopt/robots/single_dof_leg.yaml'))"
  WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE imported)
if(NOT imported EQUAL 0)
  message(FATAL_ERROR "the installed package did not import (${imported})")
endif()
