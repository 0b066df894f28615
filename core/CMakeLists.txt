add_library(psdr_core STATIC
  atomic_file.cpp camera.cpp colormap.cpp distribution.cpp envmap.cpp error.cpp gltf_loader.cpp image.cpp input_file.cpp json_reader.cpp
  light_sampler.cpp loss.cpp mesh.cpp mesh_file_checks.cpp mesh_io.cpp mitsuba_loader.cpp mitsuba_spectrum.cpp mitsuba_xml.cpp parallel.cpp parameters.cpp progress.cpp resources.cpp scene.cpp suggest.cpp
  scene_json.cpp surface_point.cpp svg_plot.cpp texture.cpp transform.cpp)
add_library(psdr::core ALIAS psdr_core)
target_include_directories(psdr_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/psdr>)
target_link_libraries(psdr_core
  PUBLIC psdr_ad glm::glm TBB::tbb
  PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json OpenMeshCore pugixml::pugixml)
file(GLOB core_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${core_headers} DESTINATION include/psdr/core)
install(TARGETS psdr_core EXPORT psdr_restirTargets ARCHIVE DESTINATION lib)
