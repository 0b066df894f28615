# Mitsuba 3 XML scenes: parsing, conventions, and renders against the same scene in our JSON.
psdr_add_test(test_mitsuba test_mitsuba.cpp LIBS psdr_test_support)
