# The psdr_restir package (python/), run with pytest against the build tree's package, one ctest
# entry per file so that `ctest -j` spreads them.
foreach(test parameters torch examples)
  add_test(NAME python_${test}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${test}.py)
  set_tests_properties(python_${test} PROPERTIES LABELS quick TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()
