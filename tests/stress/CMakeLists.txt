# Numerical stress suite and determinism across thread counts (issue 11); the ~1M-triangle mesh
# has its own binary so that it can carry its own label.
psdr_add_test(test_stress test_stress.cpp LIBS psdr_test_support)
psdr_add_test(test_determinism test_determinism.cpp LIBS psdr_test_support)
psdr_add_test(test_stress_large_mesh test_stress_large_mesh.cpp LIBS psdr_test_support)
