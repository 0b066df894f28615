// The optimisation config (docs/design.md, contract: optimisation config, with the extensions of
// docs/optimize.md), read from JSON so that every problem is one line "file: field.path: problem".
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>
#include <psdr/apps/optimize/mesh_laplacian.h>
#include <psdr/core/loss.h>
#include <psdr/integrators/pipeline/gradient_renderer.h>

namespace psdr {

// The Laplacian penalty of a vertex parameter (mesh_laplacian.h), added to the loss.
struct LaplacianConfig {
    double weight = 0.0;  // w in R(x) = (w / N) Σ ‖δ_i‖²
    LaplacianWeights weights = LaplacianWeights::Uniform;
};

struct ParameterConfig {
    std::string name;                          // e.g. "canvas.albedo"
    double lr = 0.0;                           // > 0
    std::optional<float> min, max;             // bounds after every step (albedo defaults to [0, 1])
    std::optional<LaplacianConfig> laplacian;  // <shape>.vertices only (checked by the loop)
    std::optional<double> largeStepsLambda;    // λ of the (I + λL)⁻¹ preconditioner, <shape>.vertices only
};

// Multiplies every learning rate at optimisation iteration t (0-based).
struct LearningRateSchedule {
    enum class Type { Constant, Step, Exponential };
    Type type = Type::Constant;
    int every = 1;  // step: lr · factor^floor(t / every); exponential: lr · factor^(t / every)
    double factor = 1.0;
    double scale(int iteration) const;
};

struct OptimizerConfig {
    enum class Type { Adam, SGD };
    Type type = Type::Adam;
    double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
};

// The true value of a parameter, for the param_error column: an image for a texture, numbers
// otherwise (checked against the scene when the loop starts).
struct ParameterReference {
    std::string name;
    bool fromTargetScene = false;  // the same parameter's values in the target scene
    std::filesystem::path image;   // texture reference, or empty
    std::vector<float> values;     // numeric reference
};

struct OptimizationConfig {
    std::filesystem::path file;                  // the config itself, named in every message
    std::string json;                            // as read (JSON text): echoed by the report, compared on --resume
    std::filesystem::path scene;                 // paths are resolved against the config's directory
    std::filesystem::path targetScene;           // either this ...
    std::vector<std::filesystem::path> targets;  // ... or one image per camera
    std::optional<glm::ivec2> resolution;        // film size of every view of both scenes
    std::map<std::string, std::string> defines;  // <default> values of the scenes that are Mitsuba XML
    std::vector<ParameterConfig> parameters;
    std::vector<ParameterReference> references;
    OptimizerConfig optimizer;
    LearningRateSchedule schedule;
    LossType loss = LossType::L2;
    int iterations = 100;
    GradientOptions render;   // method, spp, candidates, target visibility, ReSTIR, seed
    int targetSpp = 256;      // target_scene renders (RIS)
    int burnIn = 0;           // sampling-only passes over every view before iteration 0
    int batch = 1;            // views per iteration
    int checkpointEvery = 0;  // 0: only at the end and on SIGINT/SIGTERM
    int snapshotEvery = 10;
    // "terms"; default: what the parameters need (docs/derivations.md §4)
    std::optional<GradientTerms> terms;
    // ∂L/∂I from an independent render instead of the paths being differentiated: one more
    // sampling pass per view, but E[gradient] = ∇L for L2 even when the image is noisy (with the
    // same paths, the covariance of I and dI/dθ biases the gradient; docs/optimize.md, Limits).
    bool decorrelateLoss = true;
};

// Throws psdr::Error ("file: field: problem") on malformed JSON, unknown or missing fields and
// out-of-range values. Files are not opened here (the loop checks them against the scene).
OptimizationConfig readOptimizationConfig(const std::filesystem::path& file);
// A config held in memory, for OptimizationLoop's in-memory constructor: the same fields but
// "scene", "target_scene" and "targets"; image references are relative to `directory`. Messages
// name it "<in-memory config>".
OptimizationConfig parseOptimizationConfig(std::string_view json,
                                           const std::filesystem::path& directory = std::filesystem::current_path());
inline const std::string kInMemoryConfig = "<in-memory config>";

// The first top-level field in which two configs differ, ignoring those --resume may change (the
// run length and the output cadence: iterations, checkpoint_every, snapshot_every).
std::optional<std::string> fieldChangedForResume(const std::string& before, const std::string& now);

}  // namespace psdr
