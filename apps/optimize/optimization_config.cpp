#include <psdr/apps/optimize/optimization_config.h>

#include <climits>
#include <cmath>
#include <psdr/core/error.h>
#include <psdr/core/io/json_reader.h>

namespace psdr {

double LearningRateSchedule::scale(int iteration) const {
    switch (type) {
        case Type::Constant:
            return 1.0;
        case Type::Step:
            return std::pow(factor, double(iteration / every));
        case Type::Exponential:
            return std::pow(factor, double(iteration) / double(every));
    }
    return 1.0;
}

namespace {

// A file named by the config, relative to the config's directory.
std::filesystem::path resolve(const std::filesystem::path& directory, const JsonReader& field) {
    const std::filesystem::path p = field.string();
    return p.is_absolute() ? p : directory / p;
}

LaplacianConfig readLaplacian(const JsonReader& r) {
    r.allowOnly({"weight", "weights"});
    LaplacianConfig l;
    l.weight = r["weight"].nonNegative();
    if (r.has("weights")) {
        const std::string weights = r["weights"].string();
        if (weights == "cotangent") l.weights = LaplacianWeights::Cotangent;
        else if (weights != "uniform")
            r["weights"].fail("unknown weights '" + weights + "' (uniform or cotangent)");
    }
    return l;
}

ParameterConfig readParameter(const JsonReader& r) {
    r.allowOnly({"name", "lr", "min", "max", "laplacian", "large_steps"});
    ParameterConfig p;
    p.name = r["name"].string();
    p.lr = r["lr"].positive();
    if (r.has("min")) p.min = r["min"].single();
    if (r.has("max")) p.max = r["max"].single();
    if (p.min && p.max && !(*p.min < *p.max)) r["max"].fail("must be greater than min");
    if (r.has("laplacian")) p.laplacian = readLaplacian(r["laplacian"]);
    if (r.has("large_steps")) {
        const JsonReader largeSteps = r["large_steps"];
        largeSteps.allowOnly({"lambda"});
        p.largeStepsLambda = largeSteps["lambda"].positive();
    }
    return p;
}

LearningRateSchedule readSchedule(const JsonReader& r) {
    LearningRateSchedule s;
    if (r.isString() && r.string() == "constant") return s;
    r.allowOnly({"type", "every", "factor"});
    const std::string type = r["type"].string();
    if (type == "constant") {
        r.allowOnly({"type"});
        return s;
    }
    if (type == "step") s.type = LearningRateSchedule::Type::Step;
    else if (type == "exponential")
        s.type = LearningRateSchedule::Type::Exponential;
    else
        r["type"].fail("unknown schedule '" + type + "' (constant, step or exponential)");
    s.factor = r["factor"].positive();
    if (s.type == LearningRateSchedule::Type::Step || r.has("every")) s.every = r["every"].integer(1, INT_MAX);
    return s;
}

OptimizerConfig readOptimizer(const JsonReader& r) {
    r.allowOnly({"type", "beta1", "beta2", "eps"});
    OptimizerConfig o;
    const std::string type = r["type"].string();
    if (type == "sgd") {
        r.allowOnly({"type"});
        o.type = OptimizerConfig::Type::SGD;
        return o;
    }
    if (type != "adam") r["type"].fail("unknown optimizer '" + type + "' (adam or sgd)");
    auto unitInterval = [&](const char* key, double& value) {
        if (!r.has(key)) return;
        value = r[key].nonNegative();
        if (value >= 1.0) r[key].fail("must be in [0, 1)");
    };
    unitInterval("beta1", o.beta1);
    unitInterval("beta2", o.beta2);
    if (r.has("eps")) o.eps = r["eps"].positive();
    return o;
}

void readRestir(const JsonReader& r, RestirOptions& restir) {
    r.allowOnly({"neighbours", "radius", "normal_threshold", "confidence_cap", "weights"});
    if (r.has("neighbours")) restir.neighbours.count = r["neighbours"].integer(0, 32);
    if (r.has("radius")) restir.neighbours.radius = float(r["radius"].positive());
    if (r.has("normal_threshold")) {
        restir.neighbours.normalThreshold = float(r["normal_threshold"].number());
        if (std::abs(restir.neighbours.normalThreshold) > 1.0f) r["normal_threshold"].fail("must be in [-1, 1]");
    }
    if (r.has("confidence_cap")) restir.confidenceCap = float(r["confidence_cap"].positive());
    if (r.has("weights")) {
        const std::string name = r["weights"].string();
        const std::optional<ReuseWeights> weights = parseReuseWeights(name);
        if (!weights) r["weights"].fail("unknown reuse weights '" + name + "' (auto, algorithm3 or pairwise)");
        restir.weights = *weights;
    }
}

ParameterReference readReference(const std::filesystem::path& directory, const std::string& name, const JsonReader& r) {
    ParameterReference ref;
    ref.name = name;
    if (r.isString() && r.string() == "target_scene") {
        ref.fromTargetScene = true;
    } else if (r.isString()) {
        ref.image = resolve(directory, r);
    } else if (r.isNumber()) {
        ref.values = {r.single()};
    } else {
        r.requireArray();
        if (r.size() == 0) r.fail("expected an image file, a number or an array of numbers");
        for (size_t i = 0; i < r.size(); ++i) ref.values.push_back(r[i].single());
    }
    return ref;
}

// "terms": "all" or an array of interior, primary, pixel, secondary.
GradientTerms readTerms(const JsonReader& j) {
    GradientTerms terms;
    if (j.isString()) {
        if (j.string() != "all") j.fail("expected \"all\" or an array of interior, primary, pixel, secondary");
        return GradientTerms::all();
    }
    j.requireArray();
    if (j.size() == 0) j.fail("at least one term is needed");
    for (size_t i = 0; i < j.size(); ++i)
        if (!selectGradientTerm(terms, j[i].string()))
            j[i].fail("unknown term '" + j[i].string() + "' (interior, primary, pixel, secondary, all)");
    return terms;
}

// The config `document` named `file` in messages, its files relative to `directory`; with
// `sceneInMemory`, the loop gets the scene and targets from its caller, and the config must not
// name them.
OptimizationConfig readConfig(const nlohmann::json& document, const std::filesystem::path& file,
                              const std::filesystem::path& directory, bool sceneInMemory) {
    OptimizationConfig c;
    c.file = file;
    c.json = document.dump();
    const JsonReader root(document, file.string(), "");
    root.allowOnly({"scene",
                    "target_scene",
                    "targets",
                    "target_spp",
                    "parameters",
                    "reference",
                    "optimizer",
                    "schedule",
                    "loss",
                    "iterations",
                    "method",
                    "spp",
                    "candidates",
                    "target_visibility",
                    "restir",
                    "burn_in",
                    "batch",
                    "seed",
                    "checkpoint_every",
                    "snapshot_every",
                    "terms",
                    "primary_samples",
                    "pixel_samples",
                    "secondary_samples",
                    "edge_epsilon",
                    "decorrelate_loss",
                    "resolution",
                    "defines",
                    "comment"});
    if (sceneInMemory) {
        for (const char* given : {"scene", "target_scene", "targets"})
            if (root.has(given)) root[given].fail("the scene and the targets are given in memory: leave this out");
    } else {
        c.scene = resolve(directory, root["scene"]);
        if (root.has("target_scene") == root.has("targets"))
            root.fail("give exactly one of \"target_scene\" or \"targets\"");
    }
    if (root.has("target_scene")) c.targetScene = resolve(directory, root["target_scene"]);
    if (root.has("targets")) {
        const JsonReader targets = root["targets"];
        targets.requireArray();
        if (targets.size() == 0) targets.fail("at least one target image is needed");
        for (size_t i = 0; i < targets.size(); ++i) c.targets.push_back(resolve(directory, targets[i]));
    }
    if (root.has("resolution")) {
        const JsonReader size = root["resolution"];
        size.requireArray();
        if (size.size() != 2) size.fail("expected [width, height]");
        c.resolution = glm::ivec2(size[0].integer(1, 1 << 14), size[1].integer(1, 1 << 14));
    }
    if (root.has("defines")) {
        const JsonReader defines = root["defines"];
        defines.requireObject();
        for (const auto& item : defines.json().items())
            c.defines[item.key()] = item.value().is_number() ? item.value().dump() : defines[item.key()].string();
    }
    if (root.has("target_spp")) {
        if (!root.has("target_scene")) root["target_spp"].fail("only used with \"target_scene\"");
        c.targetSpp = root["target_spp"].integer(1, 1 << 20);
    }

    const JsonReader parameters = root["parameters"];
    parameters.requireArray();
    if (parameters.size() == 0) parameters.fail("at least one parameter is needed");
    for (size_t i = 0; i < parameters.size(); ++i) {
        c.parameters.push_back(readParameter(parameters[i]));
        for (size_t j = 0; j < i; ++j)
            if (c.parameters[j].name == c.parameters[i].name)
                parameters[i]["name"].fail("'" + c.parameters[i].name + "' is listed twice");
    }
    if (root.has("reference")) {
        const JsonReader reference = root["reference"];
        reference.requireObject();
        for (const auto& item : reference.json().items()) {
            const JsonReader r = reference[item.key()];
            bool selected = false;
            for (const ParameterConfig& p : c.parameters) selected = selected || p.name == item.key();
            if (!selected) r.fail("not one of the optimised parameters");
            c.references.push_back(readReference(directory, item.key(), r));
            if (c.references.back().fromTargetScene && !root.has("target_scene"))
                r.fail("\"target_scene\" needs a target scene");
        }
    }

    if (root.has("optimizer")) c.optimizer = readOptimizer(root["optimizer"]);
    if (root.has("schedule")) c.schedule = readSchedule(root["schedule"]);
    if (root.has("loss")) {
        const JsonReader loss = root["loss"];
        const std::string name = loss.string();
        if (name != "l1" && name != "l2") loss.fail("unknown loss '" + name + "' (l1 or l2)");
        c.loss = parseLoss(name);
    }
    c.iterations = root["iterations"].integer(1, 10'000'000);
    if (root.has("method")) {
        const JsonReader method = root["method"];
        const std::string name = method.string();
        if (name != "pt" && name != "ris" && name != "restir")
            method.fail("unknown method '" + name + "' (pt, ris or restir)");
        c.render.method = parseMethod(name);
    }
    c.render.spp = root.has("spp") ? root["spp"].integer(1, 1 << 16) : 4;
    if (root.has("candidates")) c.render.ris.candidates = root["candidates"].integer(1, 1 << 16);
    if (root.has("target_visibility")) c.render.ris.visibilityInTarget = root["target_visibility"].boolean();
    if (root.has("restir")) readRestir(root["restir"], c.render.restir);
    if (root.has("burn_in")) c.burnIn = root["burn_in"].integer(0, 1 << 20);
    if (root.has("batch")) c.batch = root["batch"].integer(1, 1 << 20);
    if (root.has("seed")) c.render.seed = uint64_t(root["seed"].integer(0, INT_MAX));
    if (root.has("checkpoint_every")) c.checkpointEvery = root["checkpoint_every"].integer(0, INT_MAX);
    if (root.has("snapshot_every")) c.snapshotEvery = root["snapshot_every"].integer(1, INT_MAX);
    if (root.has("terms")) c.terms = readTerms(root["terms"]);
    if (root.has("primary_samples")) c.render.primarySamples = root["primary_samples"].integer(0, 1 << 30);
    if (root.has("pixel_samples")) c.render.pixelSamples = root["pixel_samples"].integer(0, 1 << 30);
    if (root.has("secondary_samples")) c.render.secondarySamples = root["secondary_samples"].integer(0, 1 << 30);
    if (root.has("edge_epsilon")) {
        const double e = root["edge_epsilon"].number();
        if (!(e > 0.0 && e < 1.0))
            root["edge_epsilon"].fail("must lie in (0, 1): the fraction of edge samples drawn by length");
        c.render.edgeGuide.epsilon = float(e);
    }
    if (root.has("decorrelate_loss")) c.decorrelateLoss = root["decorrelate_loss"].boolean();
    c.render.showProgress = false;
    return c;
}

}  // namespace

OptimizationConfig readOptimizationConfig(const std::filesystem::path& file) {
    return readConfig(parseJsonFile(file), file, file.parent_path(), false);
}

OptimizationConfig parseOptimizationConfig(std::string_view json, const std::filesystem::path& directory) {
    return readConfig(parseJsonText(json, kInMemoryConfig), kInMemoryConfig, directory, true);
}

std::optional<std::string> fieldChangedForResume(const std::string& before, const std::string& now) {
    auto comparable = [](const std::string& text) {
        nlohmann::json j = nlohmann::json::parse(text);
        for (const char* key : {"iterations", "checkpoint_every", "snapshot_every", "comment"}) j.erase(key);
        return j;
    };
    const nlohmann::json a = comparable(before), b = comparable(now);
    for (const auto& item : a.items())
        if (!b.contains(item.key()) || b[item.key()] != item.value()) return item.key();
    for (const auto& item : b.items())
        if (!a.contains(item.key())) return item.key();
    return std::nullopt;
}

}  // namespace psdr
