psdr_add_bench(psdr-bench-ad bench_ad.cpp LIBS psdr_ad)
