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
    PSDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PSDR_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  set(labels quick)
  if(T_LABELS)
    set(labels ${T_LABELS})
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(ad)
