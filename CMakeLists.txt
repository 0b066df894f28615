cmake_minimum_required(VERSION 3.20)
project(psdr_restir VERSION 0.1.0 LANGUAGES CXX)

# ---- build options -------------------------------------------------------------------------
option(PSDR_NATIVE "Compile for the build machine (-march=native) instead of x86-64-v3" OFF)
option(PSDR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PSDR_BUILD_BENCH "Build the benchmarks" ON)
option(PSDR_BUILD_APPS "Build the psdr-restir command line" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")

if(PSDR_NATIVE)
  set(PSDR_ARCH_FLAGS -march=native)
else()
  set(PSDR_ARCH_FLAGS -march=x86-64-v3)   # AVX2 + FMA baseline
endif()
add_compile_options(${PSDR_ARCH_FLAGS} -Wall -Wextra -Wno-unused-parameter)
include(cmake/PsdrSanitize.cmake)

# ---- dependencies (Debian packages; scripts/setup.sh installs them) ------------------------
include(cmake/PsdrDependencies.cmake)

# ---- the library, one static target per layer (the layers of docs/architecture.md) --------
# Project headers are included as <psdr/LAYER/...> in the build tree as in the install tree: the
# build tree's include/psdr holds one link per layer folder.
set(PSDR_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${PSDR_INCLUDE_DIR}/psdr)
foreach(layer ad core geometry reservoir integrators apps)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${layer} ${PSDR_INCLUDE_DIR}/psdr/${layer} SYMBOLIC)
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/apps/facade/psdr.h ${PSDR_INCLUDE_DIR}/psdr/psdr.h SYMBOLIC)  # the umbrella
add_subdirectory(ad)
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(reservoir)
add_subdirectory(integrators)
add_subdirectory(apps)  # the optimiser and the facade always; the command line with PSDR_BUILD_APPS

add_library(psdr INTERFACE)
add_library(psdr::psdr ALIAS psdr)
target_link_libraries(psdr INTERFACE psdr_facade psdr_optimize psdr_integrators psdr_reservoir psdr_geometry psdr_io psdr_core psdr_ad)
# The psdr_restir module, when Python 3 and pybind11 are found; not in a sanitizer build, whose
# instrumented extension cannot load into Debian's uninstrumented interpreter.
if(PSDR_SANITIZE)
  message(STATUS "psdr_restir Python module: not built with PSDR_SANITIZE")
  set(PSDR_PYTHON_MODULE OFF)
else()
  add_subdirectory(python)
endif()

if(PSDR_BUILD_TESTS OR PSDR_FUZZ)
  add_subdirectory(fuzz)
endif()
add_subdirectory(bench/paper_scenes)  # the scene generator, which the tests run
if(PSDR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PSDR_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/PsdrInstall.cmake)
