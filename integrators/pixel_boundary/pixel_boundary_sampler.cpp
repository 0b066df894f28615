#include <psdr/integrators/pixel_boundary/pixel_boundary_sampler.h>

#include <algorithm>
#include <cmath>

namespace psdr {

PixelBoundarySampler::PixelBoundarySampler(const PathSampler& paths, const PassContext& pass, const Camera& camera,
                                           int sampleCount)
    : paths_(paths), pass_(pass), camera_(camera), view_(cameraKey(pass.camera)), sampleCount_(sampleCount) {
    const double w = camera.width(), h = camera.height();
    verticalLength_ = (w + 1.0) * h;  // lines x = 0 … W, each of length H
    totalLength_ = verticalLength_ + (h + 1.0) * w;
}

std::optional<BoundarySample> PixelBoundarySampler::sample(uint32_t i, PassStatistics& count) const {
    Rng rng(pass_.seed, kPurposeBoundary, pass_.frame, view_ | kPixelBoundaryKey | i, 0);
    const int w = camera_.width(), h = camera_.height();
    const double t = double(rng.next()) * totalLength_;
    const float along = rng.next();
    Vec2 film, normal;
    int inside, outside;  // pixel whose outward normal is `normal`, and the neighbour across
    if (t < verticalLength_) {
        const int line = std::min(int(t / h), w);  // x = line
        const float y = float(std::min(int(t - double(line) * h), h - 1)) + along;
        film = Vec2(float(line), y);
        normal = Vec2(-1.0f, 0.0f);  // the left border of the pixel to the right of the line
        const int row = int(y);
        inside = line < w ? row * w + line : -1;
        outside = line > 0 ? row * w + line - 1 : -1;
    } else {
        const double th = t - verticalLength_;
        const int line = std::min(int(th / w), h);  // y = line
        const float x = float(std::min(int(th - double(line) * w), w - 1)) + along;
        film = Vec2(x, float(line));
        normal = Vec2(0.0f, -1.0f);  // the top border of the pixel below the line
        const int column = int(x);
        inside = line < h ? line * w + column : -1;
        outside = line > 0 ? (line - 1) * w + column : -1;
    }
    Rng lightRng(pass_.seed, kPurposeBoundary, pass_.frame, view_ | kPixelBoundaryKey | i, 1);
    const PathSample path = paths_.sample(camera_, film, pass_.method, pass_.ris, lightRng, count);
    if (!path.hit) return std::nullopt;  // the environment does not move in the film
    const Color L = path.radiance();
    if (L == Color(0.0f) || !isFinite(L)) return std::nullopt;

    BoundarySample b;
    b.pixels[0] = inside;
    b.pixels[1] = outside;
    b.signs[1] = -1.0f;
    b.radiance = L * float(totalLength_ / double(sampleCount_));
    b.normal = normal;
    b.onSurface = true;
    b.triangle = path.triangle;
    b.bary = path.bary;
    return b;
}

}  // namespace psdr
