# jumpopt::kkt — the knot solver: a frontal LDLᵀ of KKT matrices along the chain of knots with the
# design variables as a border, served to IPOPT through MA27's entry points (ma27_entry.hpp). It
# needs neither IPOPT's headers (the adapter, src/solve/ipopt/, hands the entry points to IPOPT's
# HSL loader) nor BLAS: its dense fronts' one matrix product a front is Eigen's (header only).
add_library(jumpopt_kkt STATIC
  block_structure.cpp
  block_ldlt.cpp
  dense_front.cpp
  ma27_entry.cpp
)
add_library(jumpopt::kkt ALIAS jumpopt_kkt)
# Position independent: the Python extension (a shared object) links it through jumpopt::ipopt.
set_target_properties(jumpopt_kkt PROPERTIES EXPORT_NAME kkt OUTPUT_NAME jumpopt_kkt
                                             POSITION_INDEPENDENT_CODE ON)
target_include_directories(jumpopt_kkt PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(jumpopt_kkt PRIVATE Eigen3::Eigen jumpopt_warnings)
install(TARGETS jumpopt_kkt EXPORT jumpoptTargets)
