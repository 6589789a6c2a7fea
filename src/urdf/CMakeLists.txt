# jumpopt_urdf — planar models from URDF and robots out as URDF (include/jumpopt/urdf/).
# urdfdom reads the URDF; tinyxml2 checks its XML first (urdfdom names no line) and writes the
# exported file. Installed as the package's urdf component (its config finds urdfdom and
# tinyxml2 for the static library's link interface).
find_package(urdfdom CONFIG REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)
add_library(jumpopt_urdf STATIC
  urdf_import.cpp
  planar_tree.cpp
  urdf_xml.cpp
  import_report.cpp
  urdf_export.cpp
)
add_library(jumpopt::urdf ALIAS jumpopt_urdf)
target_include_directories(jumpopt_urdf SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
set_target_properties(jumpopt_urdf PROPERTIES EXPORT_NAME urdf OUTPUT_NAME jumpopt_urdf)
target_link_libraries(jumpopt_urdf PUBLIC jumpopt_core
  PRIVATE ${urdfdom_LIBRARIES} tinyxml2::tinyxml2 fmt::fmt jumpopt_warnings)
install(TARGETS jumpopt_urdf EXPORT jumpoptTargets)
