find_package(GTest REQUIRED)
include(GoogleTest)

# psdr_add_test(NAME SOURCES... [LIBS libs...] [LABELS labels...])
# One GoogleTest executable per unit; every TEST becomes its own ctest entry so that `ctest -j`
# spreads them over both cores. Data paths are absolute, under PSDR_SOURCE_DIR.
function(psdr_add_test name)
  cmake_parse_arguments(T "" "" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # "tests/support/...", "bench/..."
  target_compile_definitions(${name} PRIVATE
    PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(labels quick)
  if(T_LABELS)
    set(labels ${T_LABELS})
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} NO_PRETTY_VALUES
    PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

add_library(psdr_test_support STATIC support/scenes.cpp support/test_scene.cpp)
target_include_directories(psdr_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(psdr_test_support PUBLIC psdr::psdr nlohmann_json::nlohmann_json GTest::gtest)
target_compile_definitions(psdr_test_support PRIVATE
  PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One folder per source folder; stress/ and support/ are the cross-cutting suites and helpers.
add_subdirectory(ad)
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(reservoir)
add_subdirectory(integrators)
add_subdirectory(apps)
add_subdirectory(bench)
add_subdirectory(fuzz)
add_subdirectory(stress)
if(PSDR_PYTHON_MODULE)
  add_subdirectory(python)
endif()

# The layers of docs/architecture.md: <psdr/...> includes, nothing upward, no folder cycle.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layering.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS quick)

# The style of .clang-format (skipped, exit 77, without clang-format-14).
add_test(NAME format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format PROPERTIES LABELS quick SKIP_RETURN_CODE 77)
