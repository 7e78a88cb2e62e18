# Installs the libraries and headers and exports a CMake package, so that a user's project can
# say find_package(pcl_hierarchical_seg REQUIRED) and link pcl_hierarchical_seg::pcl_hierarchical_seg.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The headers use std::optional and std::variant: a consumer must compile them as C++17 at least,
# whatever its own CMAKE_CXX_STANDARD says (this travels with the exported targets).
target_compile_features(hps_core PUBLIC cxx_std_17)

install(TARGETS hps_core hps_generator pcl_hierarchical_seg
  EXPORT pcl_hierarchical_segTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/pcl_hierarchical_seg/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pcl_hierarchical_segTargets
  NAMESPACE pcl_hierarchical_seg::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_hierarchical_seg)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pcl_hierarchical_segConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pcl_hierarchical_segConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_hierarchical_seg)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pcl_hierarchical_segConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/pcl_hierarchical_segConfig.cmake
  ${PROJECT_BINARY_DIR}/pcl_hierarchical_segConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_hierarchical_seg)
