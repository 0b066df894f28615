# PSDR_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer on every project target (GCC
# or Clang). Any report aborts (no recovery), so a test that trips one fails; scripts/test.sh
# sets ASAN_OPTIONS/UBSAN_OPTIONS to match. Third-party libraries (Embree, TBB, OIIO) stay
# uninstrumented; fuzz/sanitizer.supp holds the proven third-party reports.
# PSDR_FUZZ=ON (Clang only): also instrument for libFuzzer coverage and build fuzz/.
option(PSDR_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(PSDR_FUZZ "Build the libFuzzer targets in fuzz/ (Clang; implies PSDR_SANITIZE)" OFF)

if(PSDR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PSDR_FUZZ needs Clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  set(PSDR_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(PSDR_SANITIZE)
  set(_psdr_sanitize -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${_psdr_sanitize} -O1 -g)
  add_link_options(${_psdr_sanitize})
endif()
