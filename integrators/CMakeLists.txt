add_library(psdr_integrators STATIC
  forward/direct_lighting.cpp forward/direct_ris.cpp forward/forward_renderer.cpp forward/path_sample.cpp)
add_library(psdr::integrators ALIAS psdr_integrators)
target_include_directories(psdr_integrators PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/psdr>)
target_link_libraries(psdr_integrators PUBLIC psdr_reservoir psdr_geometry psdr_core)
file(GLOB forward_headers ${CMAKE_CURRENT_SOURCE_DIR}/forward/*.h)
install(FILES ${forward_headers} DESTINATION include/psdr/integrators/forward)
install(TARGETS psdr_integrators EXPORT psdr_restirTargets ARCHIVE DESTINATION lib)
