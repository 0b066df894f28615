# psdr_ad: the tape AD (scalar and packet reverse mode). Depends on nothing else in the project.
include(CheckCXXSourceCompiles)

# Packet width: 16 lanes when the target ISA has AVX-512F (PSDR_NATIVE on such a machine), else
# 8 (AVX2). Exported as PSDR_SIMD_WIDTH so every consumer compiles the same packet layout.
string(REPLACE ";" " " _psdr_ad_arch "${PSDR_ARCH_FLAGS}")
set(CMAKE_REQUIRED_FLAGS "${_psdr_ad_arch}")
check_cxx_source_compiles("
#ifndef __AVX512F__
#error no avx512
#endif
int main() { return 0; }" PSDR_AD_HAS_AVX512)
unset(CMAKE_REQUIRED_FLAGS)
if(PSDR_AD_HAS_AVX512)
  set(_psdr_ad_width 16)
else()
  set(_psdr_ad_width 8)
endif()
set(PSDR_SIMD_WIDTH ${_psdr_ad_width} CACHE STRING "Lanes of the AD packet type (4, 8 or 16)")
message(STATUS "psdr_ad: packet width ${PSDR_SIMD_WIDTH}")

find_package(glm REQUIRED)

add_library(psdr_ad STATIC gradient.cpp)
target_include_directories(psdr_ad PUBLIC
  $<BUILD_INTERFACE:${PSDR_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_compile_definitions(psdr_ad PUBLIC PSDR_SIMD_WIDTH=${PSDR_SIMD_WIDTH})
# No implicit a*b+c contraction: fused multiply-adds are written out (fma), so the float, taped
# scalar and packet instantiations of one estimator round identically, lane by lane.
target_compile_options(psdr_ad PUBLIC -ffp-contract=off)
target_compile_features(psdr_ad PUBLIC cxx_std_20)
target_link_libraries(psdr_ad PUBLIC glm::glm)

install(TARGETS psdr_ad EXPORT psdr_restirTargets ARCHIVE DESTINATION lib)
