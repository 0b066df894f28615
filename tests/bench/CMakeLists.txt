# The benchmark harness's own arithmetic: equal-time interpolation, the error measure, cached
# references.
psdr_add_test(test_bench_support test_bench_support.cpp LIBS psdr_bench_support psdr_test_support)
# The light-candidate census on scenes whose fractions are known.
psdr_add_test(test_candidate_census test_candidate_census.cpp LIBS psdr_bench_support psdr_test_support)
