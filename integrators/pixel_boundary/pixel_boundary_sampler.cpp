#include <psdr/integrators/pixel_boundary/pixel_boundary_sampler.h>

#include <algorithm>
#include <cmath>
#include <psdr/core/morton.h>

namespace psdr {

PixelBoundarySampler::PixelBoundarySampler(const PathSampler& paths, const PassContext& pass, const Camera& camera,
                                           int sampleCount)
    : paths_(paths), pass_(pass), camera_(camera), view_(cameraKey(pass.camera)), sampleCount_(sampleCount) {
    const double w = camera.width(), h = camera.height();
    verticalLength_ = (w + 1.0) * h;  // lines x = 0 … W, each of length H
    totalLength_ = verticalLength_ + (h + 1.0) * w;
}

PixelBoundarySampler::BorderPoint PixelBoundarySampler::borderPoint(uint32_t i) const {
    Rng rng(pass_.seed, kPurposeBoundary, pass_.frame, view_ | kPixelBoundaryKey | i, 0);
    const int w = camera_.width(), h = camera_.height();
    const double t = double(rng.next()) * totalLength_;
    const float along = rng.next();
    BorderPoint p;
    if (t < verticalLength_) {
        const int line = std::min(int(t / h), w);  // x = line
        const float y = float(std::min(int(t - double(line) * h), h - 1)) + along;
        p.film = Vec2(float(line), y);
        p.normal = Vec2(-1.0f, 0.0f);  // the left border of the pixel to the right of the line
        const int row = int(y);
        p.inside = line < w ? row * w + line : -1;
        p.outside = line > 0 ? row * w + line - 1 : -1;
    } else {
        const double th = t - verticalLength_;
        const int line = std::min(int(th / w), h);  // y = line
        const float x = float(std::min(int(th - double(line) * w), w - 1)) + along;
        p.film = Vec2(x, float(line));
        p.normal = Vec2(0.0f, -1.0f);  // the top border of the pixel below the line
        const int column = int(x);
        p.inside = line < h ? line * w + column : -1;
        p.outside = line > 0 ? (line - 1) * w + column : -1;
    }
    return p;
}

uint32_t PixelBoundarySampler::orderKey(uint32_t i) const { return mortonCode(borderPoint(i).film); }

std::optional<BoundarySample> PixelBoundarySampler::sample(uint32_t i, PassStatistics& count) const {
    const BorderPoint border = borderPoint(i);
    Rng lightRng(pass_.seed, kPurposeBoundary, pass_.frame, view_ | kPixelBoundaryKey | i, 1);
    const PathSample path = paths_.sample(camera_, border.film, pass_.method, pass_.ris, lightRng, count);
    if (!path.hit) return std::nullopt;  // the environment does not move in the film
    const Color L = path.radiance();
    if (L == Color(0.0f) || !isFinite(L)) return std::nullopt;

    BoundarySample b;
    b.pixels[0] = border.inside;
    b.pixels[1] = border.outside;
    b.signs[1] = -1.0f;
    b.radiance = L * float(totalLength_ / double(sampleCount_));
    b.normal = border.normal;
    b.onSurface = true;
    b.triangle = path.triangle;
    b.bary = path.bary;
    return b;
}

}  // namespace psdr
