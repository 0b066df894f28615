find_package(GTest REQUIRED)
include(GoogleTest)

# psdr_add_test(NAME SOURCES... [LIBS libs...] [LABELS labels...])
# One GoogleTest executable per unit; every TEST becomes its own ctest entry so that `ctest -j`
# spreads them over both cores. Tests run from tests/ so data paths are stable.
function(psdr_add_test name)
  cmake_parse_arguments(T "" "" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(labels quick)
  if(T_LABELS)
    set(labels ${T_LABELS})
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} NO_PRETTY_VALUES
    PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(ad)
add_subdirectory(loaders)
if(PSDR_BUILD_BENCH)
  add_subdirectory(bench)
endif()

add_library(psdr_test_support STATIC support/scenes.cpp support/test_scene.cpp)
target_link_libraries(psdr_test_support PUBLIC psdr::psdr nlohmann_json::nlohmann_json GTest::gtest)
target_compile_definitions(psdr_test_support PRIVATE
  PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

psdr_add_test(test_camera core/test_camera.cpp LIBS psdr_core)
psdr_add_test(test_distribution core/test_distribution.cpp LIBS psdr_core)
psdr_add_test(test_svg_plot core/test_svg_plot.cpp LIBS psdr_core)
psdr_add_test(test_colormap core/test_colormap.cpp LIBS psdr_core)
psdr_add_test(test_resources core/test_resources.cpp LIBS psdr_core)
psdr_add_test(test_input_file core/test_input_file.cpp LIBS psdr_core)
psdr_add_test(test_direct_lighting integrators/test_direct_lighting.cpp LIBS psdr_test_support)
psdr_add_test(test_physics_on_t integrators/test_physics_on_t.cpp LIBS psdr_test_support)
psdr_add_test(test_envmap_texture integrators/test_envmap_texture.cpp LIBS psdr_test_support)
psdr_add_test(test_cli apps/test_cli.cpp LIBS psdr_test_support)
target_compile_definitions(test_cli PRIVATE PSDR_CLI="$<TARGET_FILE:psdr-restir>")
add_dependencies(test_cli psdr-restir)
psdr_add_test(test_grad_picture apps/test_grad_picture.cpp LIBS psdr_test_support)
target_compile_definitions(test_grad_picture PRIVATE PSDR_CLI="$<TARGET_FILE:psdr-restir>")
add_dependencies(test_grad_picture psdr-restir)

# The optimize report loads in headless Chromium without console errors, and every file it links
# exists (skipped, exit 77, where chromium is not installed).
add_test(NAME optimize_report_in_chromium
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/report_in_chromium.sh ${PROJECT_BINARY_DIR})
set_tests_properties(optimize_report_in_chromium PROPERTIES LABELS "quick" TIMEOUT 300 SKIP_RETURN_CODE 77)
psdr_add_test(test_cli_options apps/test_cli_options.cpp LIBS psdr_test_support)
target_compile_definitions(test_cli_options PRIVATE PSDR_CLI="$<TARGET_FILE:psdr-restir>")
add_dependencies(test_cli_options psdr-restir)

# The installed package works for a downstream CMake project (examples/render_scene).
add_test(NAME install_and_build_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/install_consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_build_consumer PROPERTIES LABELS "slow" TIMEOUT 600)
psdr_add_test(test_ray_tracer geometry/test_ray_tracer.cpp LIBS psdr_test_support)
psdr_add_test(test_interior_gradient integrators/test_interior_gradient.cpp LIBS psdr_test_support)
psdr_add_test(test_gradient_defaults integrators/test_gradient_defaults.cpp LIBS psdr_test_support)
psdr_add_test(test_reservoir_history integrators/test_reservoir_history.cpp LIBS psdr_test_support)
psdr_add_test(test_path_choices integrators/test_path_choices.cpp LIBS psdr_test_support)
add_subdirectory(mitsuba)
psdr_add_test(test_restir integrators/test_restir.cpp LIBS psdr_test_support)
add_subdirectory(fuzz_regressions)
add_subdirectory(optimize)
add_subdirectory(boundary)
add_subdirectory(stress)
add_subdirectory(bench_scenes)
add_subdirectory(reparam)
