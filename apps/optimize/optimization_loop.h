// The optimisation loop of paper Algorithms 7-8, with the gradient terms the parameters need (the
// config's `terms`, by default neededGradientTerms: the interior alone for textures and radiance,
// the primary, pixel and secondary boundary terms too when a parameter moves geometry): burn-in
// passes that only fill the interior and edge reservoir stores, then per iteration a mini-batch of
// views, each rendered with reuse from the stores, compared with its target, and differentiated by
// replaying the same paths. The batch's mean gradient, plus the gradient of any Laplacian penalty
// on vertex parameters and preconditioned for large-steps parameters, drives an Adam/SGD step with
// bounds; then the batch's views replace their reservoirs, the other views keep theirs, and both
// stores follow the new parameters. Flipped or degenerate triangles after a step are reported on
// stderr, not fatal. Every random number is keyed by (seed, iteration, view, pixel, sample), so the
// loop's state is its parameters, optimiser moments, iteration count and stores (see checkpoint.h).
#pragma once
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <psdr/apps/optimize/large_steps.h>
#include <psdr/apps/optimize/mesh_laplacian.h>
#include <psdr/apps/optimize/optimization_config.h>
#include <psdr/apps/optimize/optimizer.h>
#include <psdr/apps/optimize/triangle_guard.h>
#include <psdr/geometry/differentiable_scene.h>
#include <psdr/integrators/pipeline/reservoir_history.h>

namespace psdr {

// One row of loss.csv: the state at the start of an iteration (before its update).
struct IterationRecord {
    int iteration = 0;                 // 0-based
    double loss = 0.0;                 // mean over the batch's views
    double seconds = 0.0;              // loop time so far, burn-in included (snapshots excluded)
    std::optional<double> paramError;  // RMSE against the config's references
    double regularization = 0.0;       // the Laplacian penalties (not part of `loss`)
    TriangleIssues triangles;          // of all vertex parameters
};

struct Checkpoint;

class OptimizationLoop {
public:
    // Loads the scene, checks the parameters, references and targets against it, and renders the
    // targets of a target_scene (cached in targetCache/targets when targetCache is not empty: a
    // rerun with the same target scene text, spp, candidates and seed reuses them). Throws
    // psdr::Error naming the config file and field.
    OptimizationLoop(OptimizationConfig config, const std::filesystem::path& targetCache = {});
    // The same with the scene and the targets (one image per camera) given in memory: the config's
    // scene, targets and target_scene are not read (the last two must be empty), and a reference
    // may not be "target_scene". parseOptimizationConfig makes a config from JSON text.
    OptimizationLoop(OptimizationConfig config, Scene scene, std::vector<Image> targets);
    ~OptimizationLoop();

    const OptimizationConfig& config() const { return config_; }
    const DifferentiableScene& scene() const { return *scene_; }
    size_t viewCount() const { return targets_.size(); }
    const Image& target(size_t view) const { return targets_[view]; }
    // Notes for the user (e.g. mesh faces a Laplacian penalty had to leave out).
    const std::vector<std::string>& notes() const { return notes_; }

    int iteration() const { return iteration_; }  // iterations completed
    bool finished() const { return iteration_ >= config_.iterations; }
    const std::vector<IterationRecord>& history() const { return history_; }
    uint64_t skippedGradients() const { return skippedGradients_; }

    // Runs the burn-in first if it has not run yet; returns the iteration's record.
    IterationRecord step();

    // The Laplacian penalties at the current parameters (0 without any); not part of `loss`.
    double regularization() const;
    // Flipped and degenerate triangles of all vertex parameters after the latest update.
    TriangleIssues triangleIssues() const;
    // Whether any parameter is a mesh's vertices (the penalty and triangle columns apply).
    bool hasVertexParameters() const { return !watched_.empty(); }

    // RMSE of the current parameters against the references, when the config gives any.
    std::optional<double> parameterError() const;
    // The reference of a texture parameter as an image (empty when there is none).
    Image referenceImage(const std::string& name) const;
    // The view at the current parameters, for snapshots: its own random-number keys and read-only
    // use of the store, so it never changes what the optimisation does.
    Image renderView(size_t view) const;

    // Hashes of what the run reads besides the config: the scene file, the loaded scene (which
    // covers the files it refers to), the target scene file, the target images and the references.
    const std::map<std::string, std::string>& inputHashes() const { return inputs_; }

    Checkpoint checkpoint() const;
    // Continues from a checkpoint of the same config and inputs; throws psdr::Error naming the
    // changed field or input when it does not fit.
    void restore(const Checkpoint& checkpoint);

private:
    bool reuses() const { return config_.render.method == Method::ReSTIR; }
    GradientOptions viewOptions(size_t view, uint64_t frame) const;
    std::vector<size_t> batchViews(int iteration) const;
    // The constructors' steps: the parameters, optimiser, shape aids and references for `scene`;
    // the targets of the config's files or target scene; the hashes of both for --resume.
    void prepare(Scene scene);
    void loadTargets(const std::filesystem::path& targetCache);
    void hashTargetsAndReferences();
    void burnIn();
    // Re-evaluates both stores on the current geometry (Algorithm 7: updateReservoirs); `moved`:
    // the parameters changed since the reservoirs were made.
    void updateReservoirs(bool moved);
    // Sets up the Laplacian penalties, preconditioners and triangle guards of the vertex parameters.
    void prepareVertexParameters();
    void addRegularization(std::span<const float> theta, std::vector<double>& gradient) const;
    void precondition(std::vector<double>& gradient) const;
    // Checks the triangles of every vertex parameter and warns when their state changed.
    void watchTriangles(std::span<const float> theta);
    // Fails naming the first input whose hash differs from the checkpoint's.
    void checkInputs(const std::map<std::string, std::string>& saved) const;

    // A Laplacian penalty on one vertex parameter.
    struct VertexRegularizer {
        ad::ParamIndex base;
        uint32_t count;
        double weight;
        MeshLaplacian laplacian;
    };
    // The large-steps preconditioner of one vertex parameter.
    struct VertexPreconditioner {
        ad::ParamIndex base;
        uint32_t count;
        LargeStepsPreconditioner solver;
    };
    // The triangles of one vertex parameter and what was last reported about them.
    struct WatchedMesh {
        size_t parameter;  // index into config_.parameters
        ad::ParamIndex base;
        uint32_t count;
        TriangleGuard guard;
        TriangleIssues reported;
    };

    OptimizationConfig config_;
    std::map<std::string, std::string> inputs_;
    std::unique_ptr<DifferentiableScene> scene_;
    std::vector<Image> targets_;
    std::vector<std::vector<float>> references_;  // per parameter (empty when none), flat like its values
    std::unique_ptr<Optimizer> optimizer_;
    std::vector<std::string> notes_;
    std::vector<VertexRegularizer> regularizers_;
    std::vector<VertexPreconditioner> preconditioners_;
    std::vector<WatchedMesh> watched_;

    // One history for all views (empty without reuse): the interior and edge reservoirs.
    ReservoirHistory reservoirs_;
    PathChoices choices_;  // the sampling pass's choices, replayed by the backward pass

    std::vector<float> previousParameters_;  // before the last update (empty before the first)
    bool burnedIn_ = false;
    int iteration_ = 0;
    double seconds_ = 0.0;
    uint64_t skippedGradients_ = 0;
    std::vector<IterationRecord> history_;
};

}  // namespace psdr
