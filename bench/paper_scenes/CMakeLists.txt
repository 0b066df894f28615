# Generators of committed data: psdr-make-scenes writes the paper-analogue benchmark scenes
# (docs/bench-scenes.md).
add_executable(psdr-make-scenes make_paper_scenes.cpp paper_scenes.cpp scene_json_builder.cpp procedural_mesh.cpp
  reproducible_output.cpp)
target_link_libraries(psdr-make-scenes PRIVATE psdr_io nlohmann_json::nlohmann_json)
target_compile_definitions(psdr-make-scenes PRIVATE PSDR_ASSET_DATA_DIR="${PROJECT_SOURCE_DIR}/data/assets"
  PSDR_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
