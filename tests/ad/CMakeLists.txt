# Tape AD tests: finite differences, hand-derived composites, packet/scalar lane equality, and
# (in its own binary, because it replaces operator new) the no-allocation-per-path check.
find_package(TBB REQUIRED)
psdr_add_test(test_ad
  test_ops.cpp test_vector.cpp test_tape.cpp test_helpers.cpp test_packet.cpp test_fused.cpp
  LIBS psdr_ad TBB::tbb)
psdr_add_test(test_ad_alloc test_alloc.cpp LIBS psdr_ad)
