# Every dependency comes from a Debian 12 package (see scripts/setup.sh). Included by the build
# and, installed next to psdr_restirConfig.cmake, by consumers of the installed library.
find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(pugixml REQUIRED)
find_package(Threads REQUIRED)

# Debian 12's OpenImageIO config lists /usr/include/opencv4 among its include directories
# although libopenimageio-dev does not depend on OpenCV; drop include paths that do not exist.
get_target_property(_psdr_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_psdr_oiio_includes)
  set(_psdr_existing "")
  foreach(_dir IN LISTS _psdr_oiio_includes)
    if(EXISTS "${_dir}")
      list(APPEND _psdr_existing "${_dir}")
    endif()
  endforeach()
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_psdr_existing}")
endif()
