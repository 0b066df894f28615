#include <psdr/apps/optimize/optimization_loop.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <psdr/apps/optimize/checkpoint.h>
#include <psdr/core/atomic_file.h>
#include <psdr/core/content_hash.h>
#include <psdr/core/error.h>
#include <psdr/core/input_file.h>
#include <psdr/core/io/json_reader.h>
#include <psdr/core/io/scene_loader.h>
#include <psdr/core/resources.h>
#include <psdr/core/rng.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>

namespace psdr {
namespace {

// Random-number purposes of the loop, apart from those of core/rng.h.
constexpr uint64_t kPurposeBatch = 0x6261746368ull;      // "batch": which views an iteration uses
constexpr uint64_t kTargetSeedSalt = 0x746172676574ull;  // "target": targets are independent of the loop
// Snapshot renders and the independent loss renders use frames of their own, far from the loop's.
constexpr uint64_t kSnapshotFrame = uint64_t(1) << 62;
constexpr uint64_t kLossFrame = uint64_t(1) << 61;

std::string sizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

void requireFile(const OptimizationConfig& c, const std::string& field, const std::filesystem::path& path) {
    if (!std::filesystem::is_regular_file(path)) fail(c.file.string(), field, "file not found: " + path.string());
}

// Reads an image for a config field; its problems are reported under that field.
Image readFieldImage(const OptimizationConfig& c, const std::string& field, const std::filesystem::path& path) {
    requireFile(c, field, path);
    try {
        return readImage(path);
    } catch (const Error& e) {
        fail(c.file.string(), field, e.what());
    }
}

std::string fileHash(const std::filesystem::path& path) {
    ContentHash hash;
    hash.text(readInputFile(path));
    return hash.hex();
}

void hashImage(ContentHash& hash, const Image& image) {
    hash.value(image.width());
    hash.value(image.height());
    hash.values(image.pixels());
}

// Everything a loaded scene holds that rendering reads, so that an edited mesh, texture,
// environment map or include changes it even when the scene file itself is unchanged.
std::string sceneHash(const Scene& scene) {
    ContentHash hash;
    for (const Camera& camera : scene.cameras) {
        hash.value(camera.eye()), hash.value(camera.forward()), hash.value(camera.up()),
            hash.value(camera.fovYDegrees());
        hash.value(camera.width()), hash.value(camera.height());
    }
    for (const Shape& shape : scene.shapes) {
        const TriangleMesh& mesh = shape.mesh;
        hash.text(shape.name);
        hash.value(shape.material), hash.value(shape.emitter);
        hash.values(mesh.objectPositions), hash.values(mesh.triangles), hash.values(mesh.cornerUVs),
            hash.values(mesh.cornerNormals);
        hash.value(mesh.useVertexNormals);
        hash.values(mesh.positions);  // world space: covers every form of transform
    }
    for (const DiffuseMaterial& material : scene.materials) {
        hash.text(material.name);
        hash.value(material.albedo.constant());
        if (!material.albedo.isConstant()) hashImage(hash, *material.albedo.image());
    }
    for (const AreaEmitter& emitter : scene.emitters)
        hash.value(emitter.radiance), hash.value(emitter.exponent), hash.value(emitter.mesh),
            hash.value(emitter.smoothWidth);
    if (scene.envmap) {
        hashImage(hash, scene.envmap->image());
        hash.value(scene.envmap->scale()), hash.value(scene.envmap->rotateDegrees());
    }
    return hash.hex();
}

void checkViews(const OptimizationConfig& c, const std::string& field, const Scene& scene,
                const std::vector<Image>& images) {
    for (size_t v = 0; v < images.size(); ++v) {
        const Camera& camera = scene.cameras[v];
        if (images[v].width() != camera.width() || images[v].height() != camera.height())
            fail(c.file.string(), field == "targets" ? "targets[" + std::to_string(v) + "]" : field,
                 "image is " + sizeText(images[v].width(), images[v].height()) + " but camera " + std::to_string(v) +
                     " of the scene is " + sizeText(camera.width(), camera.height()));
    }
}

// A scene of the config, its views at the config's film size when it gives one, with the
// config's defines when it is Mitsuba XML.
Scene loadConfigScene(const OptimizationConfig& c, const std::filesystem::path& path) {
    if (!c.defines.empty() && !isMitsubaScene(c.scene) && !isMitsubaScene(c.targetScene))
        fail(c.file.string(), "defines",
             "only Mitsuba XML scenes have <default> parameters to set (-D or \"defines\"), and no "
             "scene of the config is XML");
    SceneLoadOptions options;
    if (isMitsubaScene(path)) options.defines = c.defines;
    options.resolution = c.resolution;
    return loadScene(path, options);
}

// The values of parameter `p` in the target scene, for a "target_scene" reference.
std::vector<float> targetSceneValues(const OptimizationConfig& c, const std::string& field, const Parameter& p) {
    requireFile(c, "target_scene", c.targetScene);
    if (p.kind == ParameterKind::Displacement)
        fail(c.file.string(), field, "a target scene has no displacement heights; give numbers for '" + p.name + "'");
    const Scene target = loadConfigScene(c, c.targetScene);
    ParameterSet set;
    try {
        set = ParameterSet(target, {p.name}, "");
    } catch (const Error& e) {
        fail(c.file.string(), field, std::string("in the target scene: ") + e.what());
    }
    if (set.size() != p.count)
        fail(c.file.string(), field,
             "the target scene's '" + p.name + "' has " + std::to_string(set.size()) + " scalars, the scene's " +
                 std::to_string(p.count));
    return set.values(target);
}

}  // namespace

OptimizationLoop::~OptimizationLoop() = default;

OptimizationLoop::OptimizationLoop(OptimizationConfig config, const std::filesystem::path& targetCache)
    : config_(std::move(config)) {
    requireFile(config_, "scene", config_.scene);
    Scene scene = loadConfigScene(config_, config_.scene);
    inputs_ = {{"scene", fileHash(config_.scene)}, {"scene_content", sceneHash(scene)}};
    if (!config_.targetScene.empty()) inputs_["target_scene"] = fileHash(config_.targetScene);
    prepare(std::move(scene));
    loadTargets(targetCache);
    hashTargetsAndReferences();
}

OptimizationLoop::OptimizationLoop(OptimizationConfig config, Scene scene, std::vector<Image> targets)
    : config_(std::move(config)) {
    const std::string file = config_.file.string();
    if (!config_.targetScene.empty() || !config_.targets.empty())
        fail(file, config_.targets.empty() ? "target_scene" : "targets",
             "the targets are given in memory: leave this out");
    inputs_ = {{"scene_content", sceneHash(scene)}};
    prepare(std::move(scene));
    const size_t views = scene_->scene().cameras.size();
    if (targets.size() != views)
        fail(file, "targets", std::to_string(targets.size()) + " image(s) for " + std::to_string(views) + " camera(s)");
    targets_ = std::move(targets);
    checkViews(config_, "targets", scene_->scene(), targets_);
    hashTargetsAndReferences();
}

void OptimizationLoop::prepare(Scene scene) {
    const std::string file = config_.file.string();
    std::vector<std::string> names;
    for (size_t i = 0; i < config_.parameters.size(); ++i) {
        const std::string field = "parameters[" + std::to_string(i) + "].name";
        const std::string& name = config_.parameters[i].name;
        try {
            (void)ParameterSet(scene, {name}, "");
        } catch (const Error& e) {
            fail(file, field, e.what());
        }
        names.push_back(name);
    }
    if (config_.batch > int(scene.cameras.size()))
        fail(file, "batch",
             "must not exceed the number of views (" + std::to_string(scene.cameras.size()) +
                 " camera(s) in the scene)");
    scene_ = std::make_unique<DifferentiableScene>(std::move(scene), names);
    if (config_.render.method == Method::ReSTIR) scene_->keepPreviousGeometry();
    config_.render.restir.weights =
        resolveReuseWeights(config_.render.restir.weights, scene_->parameters().movesGeometry());
    const ParameterSet& set = scene_->parameters();
    config_.render.terms = config_.terms.value_or(neededGradientTerms(set));

    // Learning rates and bounds per scalar.
    std::vector<double> rates(set.size());
    std::vector<float> lower(set.size(), std::numeric_limits<float>::lowest()),
        upper(set.size(), std::numeric_limits<float>::max());
    references_.resize(config_.parameters.size());
    for (const ParameterConfig& pc : config_.parameters) {
        const Parameter& p = *set.find(pc.name);
        const bool albedo = p.kind == ParameterKind::Albedo, nonNegative = albedo || p.kind == ParameterKind::Radiance;
        for (uint32_t k = p.base; k < p.base + p.count; ++k) {
            rates[k] = pc.lr;
            lower[k] = pc.min.value_or(nonNegative ? 0.0f : lower[k]);
            upper[k] = pc.max.value_or(albedo ? 1.0f : upper[k]);
        }
    }
    optimizer_ = std::make_unique<Optimizer>(config_.optimizer, std::move(rates), std::move(lower), std::move(upper));
    prepareVertexParameters();

    for (const ParameterReference& ref : config_.references) {
        const std::string field = "reference." + ref.name;
        const Parameter& p = *set.find(ref.name);
        size_t index = 0;
        while (config_.parameters[index].name != ref.name) ++index;
        std::vector<float>& values = references_[index];
        if (ref.fromTargetScene) {
            values = targetSceneValues(config_, field, p);
        } else if (!ref.image.empty()) {
            const Texture& albedo = scene_->scene().materials[size_t(p.target)].albedo;
            if (p.kind != ParameterKind::Albedo || albedo.isConstant())
                fail(file, field, "an image reference needs a texture parameter; give numbers for '" + ref.name + "'");
            const Image image = readFieldImage(config_, field, ref.image);
            const Image& texture = *albedo.image();
            if (image.width() != texture.width() || image.height() != texture.height())
                fail(file, field,
                     "image is " + sizeText(image.width(), image.height()) + " but the texture is " +
                         sizeText(texture.width(), texture.height()));
            for (const Color& c : image.pixels()) values.insert(values.end(), {c.x, c.y, c.z});
        } else if (ref.values.size() == 1) {
            values.assign(p.count, ref.values[0]);
        } else {
            if (ref.values.size() != p.count)
                fail(
                    file, field,
                    "expected " + std::to_string(p.count) + " numbers (got " + std::to_string(ref.values.size()) + ")");
            values = ref.values;
        }
    }
}

void OptimizationLoop::loadTargets(const std::filesystem::path& targetCache) {
    // One image per camera, from files or rendered from the target scene.
    const std::string file = config_.file.string();
    const size_t views = scene_->scene().cameras.size();
    if (!config_.targets.empty()) {
        if (config_.targets.size() != views)
            fail(file, "targets",
                 std::to_string(config_.targets.size()) + " image(s) for " + std::to_string(views) + " camera(s)");
        for (size_t v = 0; v < views; ++v)
            targets_.push_back(readFieldImage(config_, "targets[" + std::to_string(v) + "]", config_.targets[v]));
        checkViews(config_, "targets", scene_->scene(), targets_);
    } else {
        requireFile(config_, "target_scene", config_.targetScene);
        nlohmann::json key = {
            {"target_scene", readInputFile(config_.targetScene)},
            {"target_spp", config_.targetSpp},
            {"candidates", config_.render.ris.candidates},
            {"seed", config_.render.seed},
            {"resolution",
             config_.resolution ? nlohmann::json{config_.resolution->x, config_.resolution->y} : nlohmann::json()}};
        if (!config_.defines.empty()) key["defines"] = config_.defines;
        const std::filesystem::path dir = targetCache / "targets", keyFile = dir / "key.json";
        auto viewFile = [&](size_t v) { return dir / ("view" + std::to_string(v) + ".exr"); };
        bool cached = !targetCache.empty() && std::filesystem::exists(keyFile);
        for (size_t v = 0; cached && v < views; ++v) cached = std::filesystem::exists(viewFile(v));
        if (cached && parseJsonFile(keyFile) == key) {
            for (size_t v = 0; v < views; ++v) targets_.push_back(readImage(viewFile(v)));
        } else {
            const DifferentiableScene target(loadConfigScene(config_, config_.targetScene), {});
            if (target.scene().cameras.size() != views)
                fail(file, "target_scene",
                     "has " + std::to_string(target.scene().cameras.size()) + " camera(s), the scene " +
                         std::to_string(views));
            GradientOptions options = config_.render;
            options.method = Method::RIS;
            options.spp = config_.targetSpp;
            options.seed = mix64(config_.render.seed ^ kTargetSeedSalt);
            options.showProgress = true;
            for (size_t v = 0; v < views; ++v) {
                options.camera = int(v);
                targets_.push_back(GradientRenderer(target).render(options).image);
            }
            checkViews(config_, "target_scene", scene_->scene(), targets_);
            if (!targetCache.empty()) {
                std::filesystem::create_directories(dir);
                for (size_t v = 0; v < views; ++v) writeImage(targets_[v], viewFile(v));
                writeTextFile(keyFile, key.dump() + "\n");
            }
        }
    }
}

void OptimizationLoop::hashTargetsAndReferences() {
    ContentHash targets, references;
    for (const Image& image : targets_) hashImage(targets, image);
    for (const std::vector<float>& values : references_) references.values(values);
    inputs_["targets"] = targets.hex();
    inputs_["reference"] = references.hex();

    if (reuses()) reservoirs_ = ReservoirHistory::forCameras(scene_->scene(), config_.render.spp);
}

void OptimizationLoop::prepareVertexParameters() {
    for (size_t i = 0; i < config_.parameters.size(); ++i) {
        const ParameterConfig& pc = config_.parameters[i];
        const Parameter& p = *scene_->parameters().find(pc.name);
        if (p.kind != ParameterKind::Vertices) {
            for (const auto& [field, given] : {std::pair("laplacian", pc.laplacian.has_value()),
                                               std::pair("large_steps", pc.largeStepsLambda.has_value())})
                if (given)
                    fail(config_.file.string(), "parameters[" + std::to_string(i) + "]." + field,
                         "only <shape>.vertices parameters have a mesh to smooth (got '" + pc.name + "')");
            continue;
        }
        const TriangleMesh& mesh = scene_->scene().shapes[size_t(p.target)].mesh;
        watched_.push_back({i, p.base, p.count, TriangleGuard(mesh.objectPositions, mesh.triangles), {}});
        if (pc.largeStepsLambda)
            preconditioners_.push_back({p.base, p.count,
                                        LargeStepsPreconditioner(MeshLaplacian(mesh.objectPositions, mesh.triangles,
                                                                               LaplacianWeights::Uniform),
                                                                 *pc.largeStepsLambda)});
        if (!pc.laplacian) continue;
        regularizers_.push_back({p.base, p.count, pc.laplacian->weight,
                                 MeshLaplacian(mesh.objectPositions, mesh.triangles, pc.laplacian->weights)});
        if (const size_t skipped = regularizers_.back().laplacian.skippedFaces())
            notes_.push_back(pc.name + ": " + std::to_string(skipped) +
                             " non-manifold or degenerate face(s) take no part in its Laplacian");
    }
}

GradientOptions OptimizationLoop::viewOptions(size_t view, uint64_t frame) const {
    GradientOptions options = config_.render;
    options.camera = int(view);
    options.frame = frame;
    options.showProgress = false;
    return options;
}

std::vector<size_t> OptimizationLoop::batchViews(int iteration) const {
    std::vector<size_t> views(viewCount());
    for (size_t v = 0; v < views.size(); ++v) views[v] = v;
    if (size_t(config_.batch) >= views.size()) return views;
    // Partial Fisher-Yates shuffle keyed by (seed, iteration).
    Rng rng(config_.render.seed, kPurposeBatch, uint64_t(iteration), 0, 0);
    for (size_t i = 0; i < size_t(config_.batch); ++i) {
        const size_t j = std::min(views.size() - 1, i + size_t(rng.next() * float(views.size() - i)));
        std::swap(views[i], views[j]);
    }
    views.resize(size_t(config_.batch));
    return views;
}

void OptimizationLoop::updateReservoirs(bool moved) {
    // After a parameter update the reservoirs' targets stay on the geometry they were made on.
    reservoirs_.update(scene_->scene(),
                       moved && scene_->parameters().movesGeometry() ? &scene_->previousTracer() : nullptr);
}

void OptimizationLoop::burnIn() {
    burnedIn_ = true;
    if (!reuses()) return;
    const GradientRenderer renderer(*scene_);
    for (int b = 0; b < config_.burnIn; ++b) {
        // Every view reuses the same previous stores; they change only after the whole pass.
        for (size_t v = 0; v < viewCount(); ++v) reservoirs_.samplingPass(renderer, viewOptions(v, uint64_t(b)), v);
        for (size_t v = 0; v < viewCount(); ++v) reservoirs_.keep(v);
        updateReservoirs(false);
    }
}

IterationRecord OptimizationLoop::step() {
    Timer timer;
    if (!burnedIn_) burnIn();
    const std::vector<size_t> views = batchViews(iteration_);
    const GradientRenderer renderer(*scene_);
    std::vector<double> gradient(scene_->parameters().size(), 0.0);
    IterationRecord record{iteration_, 0.0, 0.0, parameterError(), regularization(), triangleIssues()};
    const double perView = 1.0 / double(views.size());
    for (size_t i = 0; i < views.size(); ++i) {
        const GradientOptions options = viewOptions(views[i], uint64_t(config_.burnIn + iteration_));
        ReservoirPass pass = reuses() ? reservoirs_.pass(views[i]) : ReservoirPass{};
        pass.choices = &choices_;
        const RenderResult image = renderer.render(options, pass);
        const LossResult loss = evaluateLoss(
            config_.loss,
            config_.decorrelateLoss
                ? renderer.render(viewOptions(views[i], kLossFrame + options.frame), reservoirs_.reuseOnly()).image
                : image.image,
            targets_[views[i]]);
        // The sampling pass's paths are replayed from their choices; the boundary terms reuse from
        // the same previous store, so they differentiate the same state.
        const GradientResult g = renderer.backward(loss.gradient, options, pass);
        for (size_t k = 0; k < gradient.size(); ++k) gradient[k] += g.gradient[k] * perView;
        record.loss += loss.value * perView;
    }
    std::vector<float> theta = scene_->parameterValues();
    addRegularization(theta, gradient);
    precondition(gradient);
    // The optimiser skips non-finite entries and clamps in double: theta stays finite.
    skippedGradients_ += optimizer_->step(theta, gradient, config_.schedule.scale(iteration_));
    watchTriangles(theta);
    previousParameters_ = scene_->parameterValues();
    scene_->setParameterValues(theta);
    if (reuses()) {
        // Algorithm 8: views outside the batch keep (forward) their reservoirs, interior and edge;
        // the batch's are replaced.
        for (const size_t v : views) reservoirs_.keep(v);
        updateReservoirs(true);
    }
    ++iteration_;
    seconds_ += timer.seconds();
    record.seconds = seconds_;
    history_.push_back(record);
    return record;
}

void OptimizationLoop::addRegularization(std::span<const float> theta, std::vector<double>& gradient) const {
    for (const VertexRegularizer& r : regularizers_)
        r.laplacian.addGradient(theta.subspan(r.base, r.count), r.weight, std::span(gradient).subspan(r.base, r.count));
}

void OptimizationLoop::precondition(std::vector<double>& gradient) const {
    for (const VertexPreconditioner& p : preconditioners_) p.solver.apply(std::span(gradient).subspan(p.base, p.count));
}

double OptimizationLoop::regularization() const {
    const std::vector<float> theta = scene_->parameterValues();
    double sum = 0.0;
    for (const VertexRegularizer& r : regularizers_)
        sum += r.laplacian.penalty(std::span(theta).subspan(r.base, r.count), r.weight);
    return sum;
}

void OptimizationLoop::watchTriangles(std::span<const float> theta) {
    for (WatchedMesh& w : watched_) {
        const TriangleIssues issues = w.guard.check(theta.subspan(w.base, w.count));
        if (issues == w.reported) continue;
        w.reported = issues;
        const char* name = config_.parameters[w.parameter].name.c_str();
        std::fprintf(stderr, "psdr-restir: warning: %s: parameters[%zu]: after iteration %d, ",
                     config_.file.string().c_str(), w.parameter, iteration_);
        if (issues.any())
            std::fprintf(
                stderr,
                "%zu of %zu triangles of %s are flipped (normal reversed since the start) and %zu degenerate (area "
                "below %g of the start); continuing\n",
                issues.flipped, w.guard.triangleCount(), name, issues.degenerate,
                TriangleGuard::kDegenerateAreaFraction);
        else
            std::fprintf(stderr, "no triangle of %s is flipped or degenerate any more\n", name);
    }
}

TriangleIssues OptimizationLoop::triangleIssues() const {
    TriangleIssues total;
    for (const WatchedMesh& w : watched_) {
        total.flipped += w.reported.flipped;
        total.degenerate += w.reported.degenerate;
    }
    return total;
}

std::optional<double> OptimizationLoop::parameterError() const {
    if (config_.references.empty()) return std::nullopt;
    const std::vector<float> theta = scene_->parameterValues();
    double sum = 0.0;
    size_t count = 0;
    for (size_t i = 0; i < config_.parameters.size(); ++i) {
        const std::vector<float>& ref = references_[i];
        const uint32_t base = scene_->parameters().find(config_.parameters[i].name)->base;
        for (size_t k = 0; k < ref.size(); ++k) {
            const double d = double(theta[base + k]) - double(ref[k]);
            sum += d * d;
        }
        count += ref.size();
    }
    return std::sqrt(sum / double(count));
}

Image OptimizationLoop::referenceImage(const std::string& name) const {
    const Parameter* p = scene_->parameters().find(name);
    if (!p || p->kind != ParameterKind::Albedo) return Image();
    const Texture& albedo = scene_->scene().materials[size_t(p->target)].albedo;
    for (size_t i = 0; i < config_.parameters.size(); ++i) {
        if (config_.parameters[i].name != name || references_[i].empty() || albedo.isConstant()) continue;
        Image image(albedo.image()->width(), albedo.image()->height());
        const std::vector<float>& ref = references_[i];
        for (size_t t = 0; t < image.pixelCount(); ++t) image[t] = Color(ref[3 * t], ref[3 * t + 1], ref[3 * t + 2]);
        return image;
    }
    return Image();
}

Image OptimizationLoop::renderView(size_t view) const {
    const GradientOptions options = viewOptions(view, kSnapshotFrame + uint64_t(iteration_));
    return GradientRenderer(*scene_).render(options, reservoirs_.reuseOnly()).image;
}

Checkpoint OptimizationLoop::checkpoint() const {
    Checkpoint c;
    c.config = config_.json;
    c.inputs = inputs_;
    c.iteration = iteration_;
    c.burnedIn = burnedIn_;
    c.seconds = seconds_;
    c.skippedGradients = skippedGradients_;
    c.parameters = scene_->parameterValues();
    c.previousParameters = previousParameters_;
    c.optimizer = optimizer_->state();
    c.reservoirs.assign(reservoirs_.interiorReservoirs().begin(), reservoirs_.interiorReservoirs().end());
    for (const EdgeReservoirStore& view : reservoirs_.keptEdges())
        c.edgeReservoirs.emplace_back(view.reservoirs().begin(), view.reservoirs().end());
    c.history = history_;
    return c;
}

void OptimizationLoop::checkInputs(const std::map<std::string, std::string>& saved) const {
    const std::string file = config_.file.string();
    const char* again =
        "; --resume needs the inputs the checkpoint was made with (restore them, or start again with --overwrite)";
    auto changed = [&](const char* key) {
        const auto hash = [key](const std::map<std::string, std::string>& hashes) {
            const auto at = hashes.find(key);
            return at == hashes.end() ? std::string() : at->second;
        };
        return hash(saved) != hash(inputs_);
    };
    if (changed("scene"))
        fail(file, "scene", config_.scene.string() + " changed since the checkpoint was written" + again);
    if (changed("scene_content"))
        fail(file, "scene",
             "a file the scene refers to (mesh, texture, environment map, include) changed since the checkpoint "
             "was written" +
                 std::string(again));
    if (changed("target_scene"))
        fail(file, "target_scene", config_.targetScene.string() + " changed since the checkpoint was written" + again);
    if (changed("targets"))
        fail(file, "targets", "the target images differ from the checkpoint's" + std::string(again));
    if (changed("reference"))
        fail(file, "reference", "the reference values differ from the checkpoint's" + std::string(again));
}

void OptimizationLoop::restore(const Checkpoint& c) {
    const std::string file = config_.file.string();
    if (const auto field = fieldChangedForResume(c.config, config_.json))
        fail(file, *field,
             "differs from the checkpoint's config (--resume may change only iterations, checkpoint_every "
             "and snapshot_every)");
    checkInputs(c.inputs);
    if (c.parameters.size() != scene_->parameters().size() || c.reservoirs.size() != reservoirs_.slotCount() ||
        (!c.edgeReservoirs.empty() && c.edgeReservoirs.size() != reservoirs_.viewCount()))
        fail(file, "", "the checkpoint does not fit this config's scene (parameter or reservoir count differs)");
    // The previous parameters first, so the previous geometry is where the stored reservoirs were made.
    if (c.previousParameters.size() == c.parameters.size()) scene_->setParameterValues(c.previousParameters);
    scene_->setParameterValues(c.parameters);
    previousParameters_ = c.previousParameters;
    optimizer_->setState(c.optimizer);
    reservoirs_.restore(c.reservoirs, c.edgeReservoirs);
    if (reuses()) updateReservoirs(!previousParameters_.empty());
    iteration_ = c.iteration;
    burnedIn_ = c.burnedIn;
    seconds_ = c.seconds;
    skippedGradients_ = c.skippedGradients;
    history_ = c.history;
}

}  // namespace psdr
