# A research project that uses the installed library: find_package(psdr_restir), link psdr::psdr.
cmake_minimum_required(VERSION 3.20)
project(psdr_example_render_scene LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(psdr_restir REQUIRED)
add_executable(render_scene main.cpp)
target_compile_options(render_scene PRIVATE -march=x86-64-v3)
target_link_libraries(render_scene PRIVATE psdr::psdr)
