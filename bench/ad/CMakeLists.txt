# psdr-bench-ad: primal vs taped scalar vs taped packet cost of one path contribution.
psdr_add_bench(psdr-bench-ad bench_ad.cpp LIBS psdr_ad psdr_core)
