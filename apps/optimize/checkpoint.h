// The state --resume continues from: parameters, optimiser moments and step, the iteration count,
// the loss history, the interior and edge reservoir stores. Random numbers have no state: they are
// keyed by (seed, iteration, view, pixel, sample). Written atomically (core/atomic_file.h) as CBOR
// with the large arrays as raw little-endian blobs, inside an envelope that holds the body's
// checksum, so that a damaged file is refused instead of resumed from.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>
#include <psdr/apps/optimize/optimization_loop.h>

namespace psdr {

struct Checkpoint {
    std::string config;                         // the config it was made with (JSON text)
    std::map<std::string, std::string> inputs;  // hashes of the run's inputs (OptimizationLoop::inputHashes)
    int iteration = 0;                          // iterations completed
    bool burnedIn = false;
    double seconds = 0.0;
    uint64_t skippedGradients = 0;
    std::vector<float> parameters;
    std::vector<float> previousParameters;  // before the last update: the stored reservoirs' geometry
    OptimizerState optimizer;
    // The store's material coordinates, W and M; positions are recomputed by ReservoirStore::update.
    std::vector<StoredReservoir> reservoirs;
    // Per view, the edge reservoirs of the secondary boundary (p^B by edge and parameter).
    std::vector<std::vector<EdgeReservoir>> edgeReservoirs;
    std::vector<IterationRecord> history;
};

void writeCheckpoint(const Checkpoint& checkpoint, const std::filesystem::path& path);
Checkpoint readCheckpoint(const std::filesystem::path& path);  // throws psdr::Error naming the file

}  // namespace psdr
