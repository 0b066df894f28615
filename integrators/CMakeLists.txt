add_library(psdr_integrators STATIC
  forward/direct_lighting.cpp forward/direct_ris.cpp forward/forward_renderer.cpp forward/path_sample.cpp
  pixel_boundary/pixel_boundary_sampler.cpp
  primary_boundary/primary_boundary_sampler.cpp
  secondary_boundary/secondary_boundary_sampler.cpp secondary_boundary/secondary_path.cpp secondary_boundary/shadow_edge_sampler.cpp
  pipeline/boundary_terms.cpp pipeline/frame_sequence.cpp pipeline/reservoir_history.cpp
  pipeline/gradient_renderer.cpp reparam/occluder_selection.cpp reparam/reparam_estimator.cpp)
add_library(psdr::integrators ALIAS psdr_integrators)
target_include_directories(psdr_integrators PUBLIC $<BUILD_INTERFACE:${PSDR_INCLUDE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(psdr_integrators PUBLIC psdr_reservoir psdr_geometry psdr_core psdr_ad TBB::tbb)
install(TARGETS psdr_integrators EXPORT psdr_restirTargets ARCHIVE DESTINATION lib)
