// The convolved estimator under the large light of test_reparam_convolution.cpp against finite
// differences, with enough seeds (4096 × 8 spp) for its variance; label `slow`.
#include "large_light.h"

namespace psdr::test {
namespace {

// Convolved (both antithetic pairs), the image sum matches: measured 7.44 ± 1.23 at 4096 seeds
// (8 spp) against 8.53 ± 0.95, so the 3σ bound (4.65) excludes the single rotation's 0.36
// (checked, so the bound can fail). Without the pairs it was 3.83 ± 2.12.
TEST(ReparamConvolution, ConvolvedMatchesFiniteDifferencesUnderALargeLight) {
    const Sums sums = measureSums(4096);
    const Comparison& c = sums.convolved;
    EXPECT_NEAR(c.sum, c.reference, 3.0 * combinedError(c));
    EXPECT_GT(std::abs(sums.single.sum - c.reference), 3.0 * combinedError(c)) << "the bound must be able to fail";
}

}  // namespace
}  // namespace psdr::test
