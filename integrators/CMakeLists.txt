add_library(psdr_integrators STATIC
  forward/direct_lighting.cpp forward/direct_ris.cpp forward/forward_renderer.cpp forward/path_sample.cpp
  pixel_boundary/pixel_boundary_sampler.cpp
  primary_boundary/primary_boundary_sampler.cpp
  secondary_boundary/secondary_boundary_sampler.cpp secondary_boundary/secondary_path.cpp secondary_boundary/shadow_edge_sampler.cpp
  pipeline/boundary_terms.cpp pipeline/differentiable_scene.cpp pipeline/frame_sequence.cpp pipeline/reservoir_history.cpp
  pipeline/gradient_renderer.cpp reparam/occluder_selection.cpp reparam/reparam_estimator.cpp
  optimize/checkpoint.cpp optimize/mesh_laplacian.cpp optimize/optimization_config.cpp optimize/optimization_loop.cpp
  optimize/large_steps.cpp optimize/optimizer.cpp optimize/triangle_guard.cpp)
add_library(psdr::integrators ALIAS psdr_integrators)
target_include_directories(psdr_integrators PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/psdr>)
target_link_libraries(psdr_integrators PUBLIC psdr_reservoir psdr_geometry psdr_core psdr_ad TBB::tbb)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# The Laplacian's adjacency and the large-steps solve (optimize/); Eigen is header-only and not exported.
target_link_libraries(psdr_integrators PRIVATE OpenMeshCore $<BUILD_INTERFACE:Eigen3::Eigen>)
foreach(dir boundary forward interior optimize pipeline pixel_boundary primary_boundary reparam secondary_boundary)
  file(GLOB headers ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.h)
  install(FILES ${headers} DESTINATION include/psdr/integrators/${dir})
endforeach()
install(TARGETS psdr_integrators EXPORT psdr_restirTargets ARCHIVE DESTINATION lib)
