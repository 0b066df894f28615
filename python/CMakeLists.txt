# The Python package psdr_restir (docs/python.md): the extension _core, which binds the facade
# (<psdr/psdr.h>), with __init__.py and torch.py beside it in build/python/psdr_restir, so that
# PYTHONPATH=build/python imports it; `cmake --install` puts the package in the prefix's
# site-packages (PSDR_PYTHON_INSTALL_DIR).
# Debian's interpreter by default: its dist-packages hold the numpy, torch and pytest of
# scripts/setup.sh. Pass -DPython3_EXECUTABLE=... for another.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the psdr_restir module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pybind11; print(pybind11.get_cmake_dir())"
    OUTPUT_VARIABLE pybind11_from_python OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  find_package(pybind11 CONFIG QUIET HINTS ${pybind11_from_python})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "psdr_restir Python module: not built (needs Python 3 with its headers and pybind11: "
    "pybind11-dev python3-pybind11, scripts/setup.sh)")
  set(PSDR_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
set(PSDR_PYTHON_MODULE ON PARENT_SCOPE)
message(STATUS "psdr_restir Python module: for ${Python3_EXECUTABLE} (${Python3_VERSION})")

set(package_dir ${PROJECT_BINARY_DIR}/python/psdr_restir)
pybind11_add_module(psdr_restir_core module.cpp)
set_target_properties(psdr_restir_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(psdr_restir_core PRIVATE psdr::psdr)
foreach(file __init__.py torch.py)
  configure_file(psdr_restir/${file} ${package_dir}/${file} COPYONLY)
endforeach()

set(PSDR_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
  CACHE STRING "Where `cmake --install` puts the psdr_restir package, under the prefix")
install(TARGETS psdr_restir_core LIBRARY DESTINATION ${PSDR_PYTHON_INSTALL_DIR}/psdr_restir)
install(FILES psdr_restir/__init__.py psdr_restir/torch.py DESTINATION ${PSDR_PYTHON_INSTALL_DIR}/psdr_restir)
