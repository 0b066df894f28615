# Every dependency comes from a Debian 12 package (see scripts/setup.sh). The same list is
# replayed for consumers by psdr_restirConfig.cmake, so keep the two in step.
find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(Threads REQUIRED)
