# Loader tests: mesh files through OpenMesh, glTF through tinygltf, on the assets in data/assets.
psdr_add_test(test_mesh_io test_mesh_io.cpp LIBS psdr_io)
# nlohmann_json lets the glTF tests derive emissive variants of the sample assets.
psdr_add_test(test_gltf test_gltf.cpp LIBS psdr_io nlohmann_json::nlohmann_json)
add_subdirectory(mitsuba)
