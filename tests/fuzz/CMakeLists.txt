# Fuzz regressions: the saved crash inputs and the seed corpus through the fuzz entry points.
psdr_add_test(test_fuzz_regressions test_fuzz_regressions.cpp LIBS psdr_fuzz_loaders)
