#include "integrators/optimize/checkpoint.h"

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>
#include "core/atomic_file.h"
#include "core/error.h"

namespace psdr {
namespace {

static_assert(std::endian::native == std::endian::little, "checkpoint blobs are little-endian");

constexpr int kFormatVersion = 2;  // 2: edge reservoirs, previous parameters, reservoir domains

// Appends and reads back trivially copyable values as raw bytes.
struct ByteWriter {
    std::vector<uint8_t> bytes;
    template <class T>
    void put(const T& value) {
        const auto* p = reinterpret_cast<const uint8_t*>(&value);
        bytes.insert(bytes.end(), p, p + sizeof(T));
    }
};

struct ByteReader {
    const std::vector<uint8_t>& bytes;
    const std::string& file;
    size_t at = 0;
    template <class T>
    T get() {
        if (at + sizeof(T) > bytes.size()) fail(file, "", "truncated checkpoint");
        T value;
        std::memcpy(&value, bytes.data() + at, sizeof(T));
        at += sizeof(T);
        return value;
    }
};

template <class T>
nlohmann::json blob(const std::vector<T>& values) {
    ByteWriter w;
    for (const T& v : values) w.put(v);
    return nlohmann::json::binary(std::move(w.bytes));
}

template <class T>
std::vector<T> unblob(const nlohmann::json& j, const std::string& file) {
    if (!j.is_binary() || j.get_binary().size() % sizeof(T) != 0) fail(file, "", "corrupt checkpoint");
    ByteReader r{j.get_binary(), file};
    std::vector<T> values(j.get_binary().size() / sizeof(T));
    for (T& v : values) v = r.get<T>();
    return values;
}

nlohmann::json reservoirBlob(const std::vector<StoredReservoir>& reservoirs) {
    ByteWriter w;
    for (const StoredReservoir& r : reservoirs) {
        w.put(uint8_t(r.valid));
        w.put(r.triangle);
        w.put(r.bary);
        w.put(r.side);
        w.put(r.y.triangle);
        w.put(r.y.coords);
        w.put(r.W);
        w.put(r.M);
        w.put(r.domainPosition);
        w.put(r.domainNormal);
    }
    return nlohmann::json::binary(std::move(w.bytes));
}

std::vector<StoredReservoir> reservoirsFromBlob(const nlohmann::json& j, size_t count, const std::string& file) {
    if (!j.is_binary()) fail(file, "", "corrupt checkpoint");
    ByteReader r{j.get_binary(), file};
    std::vector<StoredReservoir> reservoirs(count);
    for (StoredReservoir& s : reservoirs) {
        s.valid = r.get<uint8_t>() != 0;
        s.triangle = r.get<uint32_t>();
        s.bary = r.get<Vec2>();
        s.side = r.get<float>();
        s.y.triangle = r.get<uint32_t>();
        s.y.coords = r.get<Vec2>();
        s.W = r.get<float>();
        s.M = r.get<float>();
        s.domainPosition = r.get<Vec3>();
        s.domainNormal = r.get<Vec3>();
    }
    if (r.at != j.get_binary().size()) fail(file, "", "corrupt checkpoint");
    return reservoirs;
}

nlohmann::json edgeReservoirBlob(const std::vector<EdgeReservoir>& reservoirs) {
    ByteWriter w;
    for (const EdgeReservoir& r : reservoirs) {
        w.put(uint8_t(r.valid));
        w.put(r.shape);
        w.put(r.v0);
        w.put(r.v1);
        w.put(r.u);
        w.put(r.y.triangle);
        w.put(r.y.coords);
        w.put(r.W);
        w.put(r.M);
        w.put(r.meanWeight);
        w.put(r.edgePdf);
        w.put(uint8_t(r.reachedReceiver));
        w.put(r.receiverTriangle);
        w.put(r.receiverBary);
    }
    return nlohmann::json::binary(std::move(w.bytes));
}

std::vector<EdgeReservoir> edgeReservoirsFromBlob(const nlohmann::json& j, const std::string& file) {
    if (!j.is_binary()) fail(file, "", "corrupt checkpoint");
    ByteReader r{j.get_binary(), file};
    std::vector<EdgeReservoir> reservoirs;
    while (r.at < j.get_binary().size()) {
        EdgeReservoir e;
        e.valid = r.get<uint8_t>() != 0;
        e.shape = r.get<uint32_t>();
        e.v0 = r.get<uint32_t>();
        e.v1 = r.get<uint32_t>();
        e.u = r.get<float>();
        e.y.triangle = r.get<uint32_t>();
        e.y.coords = r.get<Vec2>();
        e.W = r.get<float>();
        e.M = r.get<float>();
        e.meanWeight = r.get<float>();
        e.edgePdf = r.get<float>();
        e.reachedReceiver = r.get<uint8_t>() != 0;
        e.receiverTriangle = r.get<uint32_t>();
        e.receiverBary = r.get<Vec2>();
        reservoirs.push_back(e);
    }
    return reservoirs;
}

}  // namespace

void writeCheckpoint(const Checkpoint& c, const std::filesystem::path& path) {
    nlohmann::json history = nlohmann::json::array();
    for (const IterationRecord& r : c.history) {
        nlohmann::json row = {r.iteration, r.loss, r.seconds};
        if (r.paramError) row.push_back(*r.paramError);
        history.push_back(row);
    }
    nlohmann::json edgeViews = nlohmann::json::array();
    for (const std::vector<EdgeReservoir>& view : c.edgeReservoirs) edgeViews.push_back(edgeReservoirBlob(view));
    const nlohmann::json j = {{"format", "psdr-restir checkpoint"},
                              {"version", kFormatVersion},
                              {"config", c.config},
                              {"iteration", c.iteration},
                              {"burned_in", c.burnedIn},
                              {"seconds", c.seconds},
                              {"skipped_gradients", c.skippedGradients},
                              {"parameters", blob(c.parameters)},
                              {"previous_parameters", blob(c.previousParameters)},
                              {"adam_m", blob(c.optimizer.m)},
                              {"adam_v", blob(c.optimizer.v)},
                              {"optimizer_step", c.optimizer.step},
                              {"reservoir_count", c.reservoirs.size()},
                              {"reservoirs", reservoirBlob(c.reservoirs)},
                              {"edge_reservoirs", edgeViews},
                              {"history", history}};
    const std::vector<uint8_t> bytes = nlohmann::json::to_cbor(j);
    writeTextFile(path, std::string(bytes.begin(), bytes.end()));
}

Checkpoint readCheckpoint(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(file, "", std::filesystem::exists(path) ? "cannot read file" : "no checkpoint to resume from");
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    try {
        const nlohmann::json j = nlohmann::json::from_cbor(std::vector<uint8_t>(s.begin(), s.end()));
        if (j.value("format", "") != "psdr-restir checkpoint" || j.value("version", 0) != kFormatVersion)
            fail(file, "", "not a psdr-restir checkpoint of format version " + std::to_string(kFormatVersion));
        Checkpoint c;
        c.config = j.at("config");
        c.iteration = j.at("iteration").get<int>();
        c.burnedIn = j.at("burned_in").get<bool>();
        c.seconds = j.at("seconds").get<double>();
        c.skippedGradients = j.at("skipped_gradients").get<uint64_t>();
        c.parameters = unblob<float>(j.at("parameters"), file);
        c.previousParameters = unblob<float>(j.at("previous_parameters"), file);
        c.optimizer.m = unblob<double>(j.at("adam_m"), file);
        c.optimizer.v = unblob<double>(j.at("adam_v"), file);
        c.optimizer.step = j.at("optimizer_step").get<uint64_t>();
        c.reservoirs = reservoirsFromBlob(j.at("reservoirs"), j.at("reservoir_count").get<size_t>(), file);
        for (const nlohmann::json& view : j.at("edge_reservoirs")) c.edgeReservoirs.push_back(edgeReservoirsFromBlob(view, file));
        for (const nlohmann::json& row : j.at("history")) {
            IterationRecord r{row.at(0).get<int>(), row.at(1).get<double>(), row.at(2).get<double>(), std::nullopt};
            if (row.size() > 3) r.paramError = row.at(3).get<double>();
            c.history.push_back(r);
        }
        return c;
    } catch (const nlohmann::json::exception&) {
        fail(file, "", "corrupt checkpoint");
    }
}

}  // namespace psdr
