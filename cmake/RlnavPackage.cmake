include(CMakePackageConfigHelpers)
set(RLNAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rlnav)
install(EXPORT rlnavTargets NAMESPACE rlnav:: DESTINATION ${RLNAV_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/rlnavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rlnavConfig.cmake INSTALL_DESTINATION ${RLNAV_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rlnavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rlnavConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/rlnavConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/RlnavFindBullet.cmake
  DESTINATION ${RLNAV_CMAKE_DIR})
