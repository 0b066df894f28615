find_package(benchmark REQUIRED)
include_directories(${PROJECT_SOURCE_DIR})  # "bench/..."

# psdr_add_bench(NAME SOURCES... LIBS libs...): a Google Benchmark binary under build/bench/.
function(psdr_add_bench name)
  cmake_parse_arguments(B "" "" "LIBS" ${ARGN})
  add_executable(${name} ${B_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# What psdr-bench and psdr-bench-scaling share (the error measures, cached references, equal-time
# interpolation, the light-candidate census); tested in tests/bench.
add_library(psdr_bench_support STATIC bench_support.cpp equal_time.cpp candidate_census.cpp)
target_link_libraries(psdr_bench_support PUBLIC psdr::psdr nlohmann_json::nlohmann_json)

add_subdirectory(ad)
add_subdirectory(scaling)
add_subdirectory(reparam)
add_subdirectory(python)

psdr_add_bench(psdr-bench-render render_bench.cpp LIBS psdr::psdr embree)
psdr_add_bench(psdr-bench-gradient gradient_bench.cpp LIBS psdr::psdr)
psdr_add_bench(psdr-bench-reservoir reservoir_bench.cpp LIBS psdr::psdr)
find_package(CLI11 REQUIRED)
add_executable(psdr-bench psdr_bench.cpp image_suites.cpp inverse_suite.cpp)
target_link_libraries(psdr-bench PRIVATE psdr_bench_support CLI11::CLI11)
target_compile_definitions(psdr-bench PRIVATE PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(psdr-bench-reuse reuse_study.cpp)
target_link_libraries(psdr-bench-reuse PRIVATE psdr_bench_support CLI11::CLI11)
target_compile_definitions(psdr-bench-reuse PRIVATE PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
