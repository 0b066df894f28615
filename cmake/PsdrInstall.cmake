# `cmake --install` puts the static libraries, headers and a CMake package config under the prefix,
# so another project can `find_package(psdr_restir)`, link `psdr::psdr` and include <psdr/psdr.h>.
include(CMakePackageConfigHelpers)

# The installed headers are the public surface: <psdr/psdr.h> and the extras below, with every
# project header they include, transitively. The rest (the tape sinks, the samplers' internals, the
# loaders' parsers, the command line) stays in the source tree.
set(psdr_public_roots apps/facade/psdr.h integrators/pipeline/frame_sequence.h integrators/pipeline/central_difference.h)
set(psdr_pending ${psdr_public_roots})
set(psdr_public_headers)
while(psdr_pending)
  list(POP_FRONT psdr_pending header)
  if(header IN_LIST psdr_public_headers)
    continue()
  endif()
  list(APPEND psdr_public_headers ${header})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${header})
  file(STRINGS ${PROJECT_SOURCE_DIR}/${header} includes REGEX "^#include <psdr/")
  foreach(line ${includes})
    string(REGEX REPLACE "^#include <psdr/([^>]+)>.*" "\\1" included "${line}")
    list(APPEND psdr_pending ${included})
  endforeach()
endwhile()
foreach(header ${psdr_public_headers})
  if(header STREQUAL "apps/facade/psdr.h")
    install(FILES ${PROJECT_SOURCE_DIR}/${header} DESTINATION include/psdr)
  else()
    get_filename_component(folder ${header} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/${header} DESTINATION include/psdr/${folder})
  endif()
endforeach()
install(TARGETS psdr EXPORT psdr_restirTargets)
install(EXPORT psdr_restirTargets NAMESPACE psdr:: DESTINATION lib/cmake/psdr_restir)
configure_package_config_file(cmake/psdr_restirConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/psdr_restirConfig.cmake INSTALL_DESTINATION lib/cmake/psdr_restir)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/psdr_restirConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/psdr_restirConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/psdr_restirConfigVersion.cmake
  cmake/PsdrDependencies.cmake DESTINATION lib/cmake/psdr_restir)
