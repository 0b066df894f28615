# The benchmark harness's own arithmetic: equal-time interpolation, the error measure, cached
# references.
if(PSDR_BUILD_BENCH)
  psdr_add_test(test_bench_support test_bench_support.cpp LIBS psdr_bench_support)
endif()
add_subdirectory(paper_scenes)
