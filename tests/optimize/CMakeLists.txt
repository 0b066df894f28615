psdr_add_test(test_optimize_loop test_optimize_loop.cpp LIBS psdr_test_support)
psdr_add_test(test_optimize_cli test_optimize_cli.cpp LIBS psdr_test_support)
target_compile_definitions(test_optimize_cli PRIVATE PSDR_CLI="$<TARGET_FILE:psdr-restir>")
add_dependencies(test_optimize_cli psdr-restir)
