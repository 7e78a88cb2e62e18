# Installs the libraries and headers and exports a CMake package, so that a user's project can
# say find_package(pcl_hierarchical_seg REQUIRED) and link pcl_hierarchical_seg::pcl_hierarchical_seg.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS hps_core hps_generator pcl_hierarchical_seg
  EXPORT pcl_hierarchical_segTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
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
