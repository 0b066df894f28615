# The loader entry points (fuzz_loaders.h), for the regression replay in the normal build, and
# with PSDR_FUZZ=ON (Clang) one libFuzzer target fuzz_<loader> per entry point; fuzz/run.sh runs
# them for a bounded time on fuzz/corpus/<loader>.
add_library(psdr_fuzz_loaders STATIC fuzz_loaders.cpp)
target_include_directories(psdr_fuzz_loaders PUBLIC ${PROJECT_SOURCE_DIR})  # "fuzz/..."
target_link_libraries(psdr_fuzz_loaders PUBLIC psdr_io psdr_optimize)  # the loaders and the optimisation config

if(PSDR_FUZZ)
  foreach(loader scene_json mitsuba_xml mesh gltf optimize_config)
    add_executable(fuzz_${loader} fuzz_target.cpp)
    target_compile_definitions(fuzz_${loader} PRIVATE PSDR_FUZZ_LOADER="${loader}")
    target_link_libraries(fuzz_${loader} PRIVATE psdr_fuzz_loaders)
    target_link_options(fuzz_${loader} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
