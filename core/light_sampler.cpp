#include <psdr/core/light_sampler.h>

#include <algorithm>

namespace psdr {

LightSampler::LightSampler(const Scene& scene) : scene_(&scene) {
    slotOfTriangle_.assign(scene.triangleCount(), -1);
    // Powers in double: radiance × area can pass the float range (weights are scaled to the
    // largest before they become the float distribution).
    std::vector<double> powers;
    double areaPower = 0.0, largest = 0.0;
    for (const AreaEmitter& emitter : scene.emitters) {
        const TriangleMesh& mesh = scene.shapes[emitter.mesh].mesh;
        const glm::dvec3 radiance(emitter.radiance);
        const double perArea = (radiance.x + radiance.y + radiance.z) / 3.0 * double(emitter.powerFactor());
        for (uint32_t t = 0; t < mesh.triangleCount(); ++t) {
            const double w = perArea * double(mesh.area(t));
            if (!(w > 0.0f)) continue;
            const uint32_t id = scene.globalTriangle(uint32_t(emitter.mesh), t);
            slotOfTriangle_[id] = int32_t(triangles_.size());
            triangles_.push_back(id);
            normals_.push_back(glm::normalize(mesh.areaNormal(t)));
            powers.push_back(w);
            areaPower += w;
            largest = std::max(largest, w);
        }
    }
    std::vector<float> weights;
    for (double w : powers) weights.push_back(float(w / largest));
    distribution_ = Distribution1D(weights);
    for (size_t i = 0; i < triangles_.size(); ++i) {
        const TriangleRef ref = scene.locate(triangles_[i]);
        areaPdf_.push_back(distribution_.probability(i) / scene.shapes[ref.shape].mesh.area(ref.local));
    }
    if (scene.envmap) {
        // Flux of the environment through the scene's bounding sphere: (∫ L dω) · π r².
        const float r = std::max(scene.bounds().radius(), 1e-6f);
        const double envPower = double(scene.envmap->power()) * kPi * r * r;
        environmentProbability_ = areaPower > 0.0 ? float(envPower / (envPower + areaPower)) : 1.0f;
        if (!(envPower > 0.0)) environmentProbability_ = 0.0f;
    }
}

LightSample LightSampler::sample(float u0, float u1, float u2) const {
    LightSample y;
    // No emitter with power (a dark scene): an environment sample of density 0, which callers skip.
    if (triangles_.empty() && !(environmentProbability_ > 0.0f)) return y;
    if (u0 < environmentProbability_) {
        float pdfDir;
        y.coords = scene_->envmap->directionToUV(scene_->envmap->sample(Vec2(u1, u2), &pdfDir));
        return y;
    }
    // Reuse u0 within the area branch so one uniform picks both branch and triangle.
    const float ua = environmentProbability_ > 0.0f
                         ? std::min((u0 - environmentProbability_) / (1.0f - environmentProbability_), 0x1.fffffep-1f)
                         : u0;
    y.triangle = triangles_[distribution_.sample(ua)];
    y.coords = uniformTriangleBarycentrics(u1, u2);
    return y;
}

float LightSampler::pdf(const LightSample& y) const {
    if (y.isEnvironment())
        return environmentProbability_ > 0.0f
                   ? environmentProbability_ * scene_->envmap->pdf(scene_->envmap->uvToDirection(y.coords))
                   : 0.0f;
    const int32_t slot = slotOfTriangle_[y.triangle];
    return slot < 0 ? 0.0f : (1.0f - environmentProbability_) * areaPdf_[size_t(slot)];
}

LightVertex LightSampler::resolve(const LightSample& y) const {
    LightVertex v;
    if (y.isEnvironment()) {
        if (!scene_->envmap) return v;  // the sample of a dark scene: nothing is emitted
        v.atInfinity = true;
        v.direction = scene_->envmap->uvToDirection(y.coords);
        return v;
    }
    const int32_t slot = slotOfTriangle_[y.triangle];
    if (slot < 0) return v;  // not an emitter triangle: emitter stays null, nothing is emitted
    const TriangleRef ref = scene_->locate(y.triangle);
    const Shape& shape = scene_->shapes[ref.shape];
    v.position = shape.mesh.point(ref.local, y.coords);
    v.normal = normals_[size_t(slot)];
    v.emitter = &scene_->emitters[shape.emitter];
    return v;
}

}  // namespace psdr
