# jumpopt::ipopt — the IPOPT adapter and the derivative checker. IPOPT headers stay private: the
# public headers (include/jumpopt/solve/) are solver-independent except ipopt_solver.hpp, which
# only names jumpopt types.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(jumpopt_ipopt
  ipopt_solver.cpp
  ipopt_status.cpp
  tnlp_adapter.cpp
  ipopt_process.cpp
  blas_dispatch.cpp
  knot_linear_solver.cpp
  ../derivative_check.cpp
)
add_library(jumpopt::ipopt ALIAS jumpopt_ipopt)
set_target_properties(jumpopt_ipopt PROPERTIES EXPORT_NAME ipopt OUTPUT_NAME jumpopt_ipopt)
target_include_directories(jumpopt_ipopt PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(jumpopt_ipopt
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::IPOPT jumpopt::kkt jumpopt_warnings ${CMAKE_DL_LIBS})
# blas_dispatch.cpp's dgemm_ serves MUMPS only if the program defines and exports it: nothing in
# the program calls it, so the linker is told to take it from the archive and to export it.
target_link_options(jumpopt_ipopt INTERFACE
  "LINKER:--undefined=dgemm_" "LINKER:--export-dynamic-symbol=dgemm_")
install(TARGETS jumpopt_ipopt EXPORT jumpoptTargets)
