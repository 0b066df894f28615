# The command line, run as a user runs it.
foreach(test test_cli test_grad_picture test_cli_options)
  psdr_add_test(${test} ${test}.cpp LIBS psdr_test_support)
  target_compile_definitions(${test} PRIVATE PSDR_CLI="$<TARGET_FILE:psdr-restir>")
  add_dependencies(${test} psdr-restir)
endforeach()

# The optimize report loads in headless Chromium without console errors, and every file it links
# exists (skipped, exit 77, where chromium is not installed).
add_test(NAME optimize_report_in_chromium
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_in_chromium.sh ${PROJECT_BINARY_DIR})
set_tests_properties(optimize_report_in_chromium PROPERTIES LABELS "quick" TIMEOUT 300 SKIP_RETURN_CODE 77)

# The installed package works for a downstream CMake project (examples/consumer).
add_test(NAME install_and_build_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_build_consumer PROPERTIES LABELS "slow" TIMEOUT 600)
add_subdirectory(optimize)
add_subdirectory(facade)
