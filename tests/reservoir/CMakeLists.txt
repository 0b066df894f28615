psdr_add_test(test_restir test_restir.cpp LIBS psdr_test_support)
