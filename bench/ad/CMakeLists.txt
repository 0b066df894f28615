# psdr-bench-ad: primal vs taped scalar vs taped packet cost of one path contribution.
psdr_add_bench(psdr-bench-ad bench_ad.cpp LIBS psdr_ad psdr_core)
# On start the bench checks that its hand-written gradient equals the tape's and is not zero (a
# contribution that is zero on every path times a sweep that skips every node): run as a test.
if(PSDR_BUILD_TESTS)
  add_test(NAME BenchAd.HandAndPacketGradientsEqualTape COMMAND psdr-bench-ad --benchmark_filter=BM_Primal --benchmark_min_time=0.01)
  set_tests_properties(BenchAd.HandAndPacketGradientsEqualTape PROPERTIES LABELS quick)
endif()
