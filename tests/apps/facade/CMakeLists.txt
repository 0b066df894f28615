psdr_add_test(test_session test_session.cpp LIBS psdr_test_support)
