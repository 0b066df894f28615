# psdr-bench-scaling: time per gradient iteration (PT, RIS, ReSTIR) against image size, emitter
# count, mesh size and RIS candidate count; ReSTIR overhead and 1 → 2 thread scaling (docs/scaling.md).
find_package(CLI11 REQUIRED)
add_executable(psdr-bench-scaling psdr_bench_scaling.cpp scaling_scene.cpp gradient_iteration.cpp fit.cpp)
target_link_libraries(psdr-bench-scaling PRIVATE psdr_bench_support CLI11::CLI11 TBB::tbb)
# psdr-bench-iteration: one configuration for many iterations, to profile it (docs/scaling.md).
add_executable(psdr-bench-iteration psdr_bench_iteration.cpp scaling_scene.cpp gradient_iteration.cpp)
target_link_libraries(psdr-bench-iteration PRIVATE psdr_bench_support CLI11::CLI11)
