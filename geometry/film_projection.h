// The camera projection on the scalar type T: the film point s(x) of a world point, so that film
// velocities of moving points (boundary terms, docs/derivations.md §3) come out of the tape.
#pragma once
#include <psdr/ad/ad.h>
#include <psdr/core/camera.h>

namespace psdr {

template <class T>
ad::Vec2<T> projectToFilm(const Camera& camera, const ad::Vec3<T>& x) {
    using namespace psdr::ad;
    const ad::Vec3<T> d = x - ad::Vec3<T>(camera.eye());
    const T z = dot(d, ad::Vec3<T>(camera.forward()));
    const float t = camera.tanHalfFov(), aspect = float(camera.width()) / float(camera.height());
    const T px = dot(d, ad::Vec3<T>(camera.right())) / (z * (t * aspect));
    const T py = dot(d, ad::Vec3<T>(camera.up())) / (z * t);
    return ad::Vec2<T>((px + 1.0f) * (0.5f * float(camera.width())), (1.0f - py) * (0.5f * float(camera.height())));
}

}  // namespace psdr
