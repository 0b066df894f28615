# psdr_optimize: the application layer of inverse rendering (the optimisation loop, its JSON
# config, checkpoints and the HTML report), linked by the command line and the benchmarks.
add_library(psdr_optimize STATIC
  checkpoint.cpp large_steps.cpp mesh_laplacian.cpp optimization_config.cpp optimization_loop.cpp optimizer.cpp
  optimize_report.cpp triangle_guard.cpp)
add_library(psdr::optimize ALIAS psdr_optimize)
target_include_directories(psdr_optimize PUBLIC $<BUILD_INTERFACE:${PSDR_INCLUDE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(psdr_optimize PUBLIC psdr_integrators psdr_io PRIVATE nlohmann_json::nlohmann_json)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# The Laplacian's adjacency and the large-steps solve; Eigen is header-only and not exported.
target_link_libraries(psdr_optimize PRIVATE OpenMeshCore $<BUILD_INTERFACE:Eigen3::Eigen>)
install(TARGETS psdr_optimize EXPORT psdr_restirTargets ARCHIVE DESTINATION lib)
