# psdr_io: the scene loaders (scene JSON, glTF, Mitsuba XML, mesh files and their checks), above
# the scene model of core/.
add_library(psdr_io STATIC
  gltf_loader.cpp json_reader.cpp mesh_file_checks.cpp mesh_io.cpp mitsuba_loader.cpp mitsuba_spectrum.cpp
  mitsuba_xml.cpp scene_json.cpp)
add_library(psdr::io ALIAS psdr_io)
target_include_directories(psdr_io PUBLIC $<BUILD_INTERFACE:${PSDR_INCLUDE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(psdr_io
  PUBLIC psdr_core
  PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json OpenMeshCore pugixml::pugixml)
install(TARGETS psdr_io EXPORT psdr_restirTargets ARCHIVE DESTINATION lib)
