// Spectra in Mitsuba scenes ("wavelength:value, ..." lists) reduced to linear sRGB the way
// Mitsuba's RGB variants do: integrate against the CIE 1931 2° colour-matching functions (here the
// multi-lobe fit of Wyman, Sloan & Shirley 2013), normalise by ∫ȳ, then XYZ → linear sRGB (D65).
#pragma once
#include <vector>
#include <psdr/core/math.h>

namespace psdr::mitsuba {

struct SpectrumSample {
    float wavelength;  // nanometres
    float value;
};

// CIE 1931 x̄, ȳ, z̄ at a wavelength in nanometres (analytic fit).
Vec3 cieXyz(float wavelength);
Vec3 xyzToLinearSrgb(const Vec3& xyz);

// The spectrum is linear between samples (sorted by wavelength) and zero outside them; a constant
// spectrum of 1 has Y = 1. The result may be negative (out of gamut): callers clamp.
Color spectrumToLinearSrgb(const std::vector<SpectrumSample>& samples);

}  // namespace psdr::mitsuba
