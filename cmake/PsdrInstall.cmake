# `cmake --install` puts the static libraries, headers and a CMake package config under the prefix,
# so another project can `find_package(psdr_restir)` and link `psdr::psdr`.
include(CMakePackageConfigHelpers)
install(TARGETS psdr EXPORT psdr_restirTargets)
install(EXPORT psdr_restirTargets NAMESPACE psdr:: DESTINATION lib/cmake/psdr_restir)
configure_package_config_file(cmake/psdr_restirConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/psdr_restirConfig.cmake INSTALL_DESTINATION lib/cmake/psdr_restir)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/psdr_restirConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/psdr_restirConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/psdr_restirConfigVersion.cmake
  cmake/PsdrDependencies.cmake DESTINATION lib/cmake/psdr_restir)
