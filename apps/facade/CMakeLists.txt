# psdr_facade: the Session of <psdr/psdr.h>, the front door of the library (docs/architecture.md).
add_library(psdr_facade STATIC session.cpp)
add_library(psdr::facade ALIAS psdr_facade)
target_include_directories(psdr_facade PUBLIC $<BUILD_INTERFACE:${PSDR_INCLUDE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(psdr_facade PUBLIC psdr_optimize psdr_integrators psdr_io)
install(TARGETS psdr_facade EXPORT psdr_restirTargets ARCHIVE DESTINATION lib)
