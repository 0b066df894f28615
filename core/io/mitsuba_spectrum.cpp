#include <psdr/core/io/mitsuba_spectrum.h>

#include <cmath>

namespace psdr::mitsuba {
namespace {

// Integration range and step of Mitsuba's own CIE table (360–830 nm); the fit is smooth, so a
// 1 nm midpoint rule is far more accurate than the fit itself.
constexpr float kMinWavelength = 360.0f, kMaxWavelength = 830.0f, kStep = 1.0f;

// A Gaussian lobe with different widths left and right of its mean.
float lobe(float x, float mean, float sigmaLeft, float sigmaRight) {
    const float t = (x - mean) / (x < mean ? sigmaLeft : sigmaRight);
    return std::exp(-0.5f * t * t);
}

float integralOfY() {
    double sum = 0.0;
    for (float l = kMinWavelength + 0.5f * kStep; l < kMaxWavelength; l += kStep) sum += cieXyz(l).y * kStep;
    return float(sum);
}

}  // namespace

Vec3 cieXyz(float l) {
    return {1.056f * lobe(l, 599.8f, 37.9f, 31.0f) + 0.362f * lobe(l, 442.0f, 16.0f, 26.7f) -
                0.065f * lobe(l, 501.1f, 20.4f, 26.2f),
            0.821f * lobe(l, 568.8f, 46.9f, 40.5f) + 0.286f * lobe(l, 530.9f, 16.3f, 31.1f),
            1.217f * lobe(l, 437.0f, 11.8f, 36.0f) + 0.681f * lobe(l, 459.0f, 26.0f, 13.8f)};
}

Vec3 xyzToLinearSrgb(const Vec3& c) {
    return {3.2404542f * c.x - 1.5371385f * c.y - 0.4985314f * c.z,
            -0.9692660f * c.x + 1.8760108f * c.y + 0.0415560f * c.z,
            0.0556434f * c.x - 0.2040259f * c.y + 1.0572252f * c.z};
}

Color spectrumToLinearSrgb(const std::vector<SpectrumSample>& s) {
    static const float normalisation = 1.0f / integralOfY();
    glm::dvec3 xyz(0.0);
    size_t k = 0;  // s[k], s[k+1] bracket the current wavelength
    for (float l = kMinWavelength + 0.5f * kStep; l < kMaxWavelength; l += kStep) {
        if (s.empty() || l < s.front().wavelength || l > s.back().wavelength) continue;
        while (k + 2 < s.size() && l > s[k + 1].wavelength) ++k;
        float value = s[k].value;
        if (k + 1 < s.size() && s[k + 1].wavelength > s[k].wavelength) {
            const float t = (l - s[k].wavelength) / (s[k + 1].wavelength - s[k].wavelength);
            value += t * (s[k + 1].value - s[k].value);
        }
        xyz += glm::dvec3(cieXyz(l)) * double(value * kStep);
    }
    return xyzToLinearSrgb(Vec3(xyz) * normalisation);
}

}  // namespace psdr::mitsuba
