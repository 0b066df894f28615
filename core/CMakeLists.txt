# The scene model and its math; the file formats that build a scene are the sub-layer core/io above it.
add_library(psdr_core STATIC
  atomic_file.cpp camera.cpp colormap.cpp distribution.cpp envmap.cpp error.cpp image.cpp input_file.cpp
  light_sampler.cpp loss.cpp mesh.cpp parallel.cpp parameters.cpp progress.cpp resources.cpp scene.cpp suggest.cpp
  surface_point.cpp svg_plot.cpp texture.cpp transform.cpp)
add_library(psdr::core ALIAS psdr_core)
target_include_directories(psdr_core PUBLIC $<BUILD_INTERFACE:${PSDR_INCLUDE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(psdr_core
  PUBLIC psdr_ad glm::glm TBB::tbb
  PRIVATE OpenImageIO::OpenImageIO)
install(TARGETS psdr_core EXPORT psdr_restirTargets ARCHIVE DESTINATION lib)
add_subdirectory(io)
