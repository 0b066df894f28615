# The texture step from C++, against which texture_step.py measures the Python binding.
add_executable(psdr-bench-texture-step texture_step.cpp)
target_link_libraries(psdr-bench-texture-step PRIVATE psdr::psdr)
target_compile_definitions(psdr-bench-texture-step PRIVATE PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
