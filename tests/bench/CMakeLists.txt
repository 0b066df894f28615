# The benchmark harness's own arithmetic: equal-time interpolation, the error measure, cached
# references; and the light-candidate census on scenes whose fractions are known.
if(PSDR_BUILD_BENCH)
  psdr_add_test(test_bench_support test_bench_support.cpp LIBS psdr_bench_support psdr_test_support)
  psdr_add_test(test_candidate_census test_candidate_census.cpp LIBS psdr_bench_support psdr_test_support)
endif()
add_subdirectory(paper_scenes)
