psdr_add_test(test_paper_scenes test_paper_scenes.cpp LIBS psdr_test_support)
target_compile_definitions(test_paper_scenes PRIVATE PSDR_MAKE_SCENES="$<TARGET_FILE:psdr-make-scenes>")
add_dependencies(test_paper_scenes psdr-make-scenes)
