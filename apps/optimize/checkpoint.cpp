#include <psdr/apps/optimize/checkpoint.h>

#include <bit>
#include <cstring>
#include <nlohmann/json.hpp>
#include <psdr/core/atomic_file.h>
#include <psdr/core/content_hash.h>
#include <psdr/core/error.h>
#include <psdr/core/input_file.h>

namespace psdr {
namespace {

static_assert(std::endian::native == std::endian::little, "checkpoint blobs are little-endian");

// 2: edge reservoirs, previous parameters, reservoir domains; 3: history rows with penalty and
// triangles; 4: input hashes, and the body inside a checksummed envelope
constexpr int kFormatVersion = 4;
[[noreturn]] void corrupted(const std::string& file, const std::string& why) {
    fail(file, "", "the checkpoint is corrupted (" + why + "); start again with --overwrite");
}

std::string checksum(const std::vector<uint8_t>& body) {
    ContentHash hash;
    hash.bytes(body.data(), body.size());
    return hash.hex();
}

// Appends and reads back trivially copyable values as raw bytes. Both are archives for the field
// lists below, so that a record's fields are listed once for writing and reading.
struct ByteWriter {
    std::vector<uint8_t> bytes;
    template <class T>
    void operator()(const T& value) {
        const auto* p = reinterpret_cast<const uint8_t*>(&value);
        bytes.insert(bytes.end(), p, p + sizeof(T));
    }
    void flag(bool value) { (*this)(uint8_t(value)); }
};

struct ByteReader {
    const std::vector<uint8_t>& bytes;
    const std::string& file;
    size_t at = 0;
    template <class T>
    void operator()(T& value) {
        if (at + sizeof(T) > bytes.size()) corrupted(file, "a blob ends early");
        std::memcpy(&value, bytes.data() + at, sizeof(T));
        at += sizeof(T);
    }
    void flag(bool& value) {
        uint8_t byte;
        (*this)(byte);
        value = byte != 0;
    }
};

// Field lists: R is the record, const when writing.
struct ValueFields {
    template <class Archive, class R>
    void operator()(Archive& a, R& value) const {
        a(value);
    }
};

struct StoredReservoirFields {
    template <class Archive, class R>
    void operator()(Archive& a, R& r) const {
        a.flag(r.valid);
        a(r.triangle), a(r.bary), a(r.side), a(r.y.triangle), a(r.y.coords), a(r.W), a(r.M);
        a(r.domainPosition), a(r.domainNormal);
    }
};

struct EdgeReservoirFields {
    template <class Archive, class R>
    void operator()(Archive& a, R& r) const {
        a.flag(r.valid);
        a(r.shape), a(r.v0), a(r.v1), a(r.u), a(r.y.triangle), a(r.y.coords), a(r.W), a(r.M);
        a(r.meanWeight), a(r.edgePdf);
        a.flag(r.reachedReceiver);
        a(r.receiverTriangle), a(r.receiverBary);
    }
};

template <class Fields = ValueFields, class T>
nlohmann::json blob(const std::vector<T>& records) {
    ByteWriter w;
    for (const T& r : records) Fields{}(w, r);
    return nlohmann::json::binary(std::move(w.bytes));
}

template <class T, class Fields = ValueFields>
std::vector<T> unblob(const nlohmann::json& j, const std::string& file) {
    if (!j.is_binary()) corrupted(file, "a blob is missing");
    ByteReader r{j.get_binary(), file};
    std::vector<T> records;
    while (r.at < r.bytes.size()) Fields{}(r, records.emplace_back());
    return records;
}

}  // namespace

void writeCheckpoint(const Checkpoint& c, const std::filesystem::path& path) {
    nlohmann::json history = nlohmann::json::array();
    for (const IterationRecord& r : c.history) {
        nlohmann::json row = {{"iteration", r.iteration},       {"loss", r.loss},
                              {"seconds", r.seconds},           {"regularization", r.regularization},
                              {"flipped", r.triangles.flipped}, {"degenerate", r.triangles.degenerate}};
        if (r.paramError) row["param_error"] = *r.paramError;
        history.push_back(row);
    }
    nlohmann::json edgeViews = nlohmann::json::array();
    for (const std::vector<EdgeReservoir>& view : c.edgeReservoirs)
        edgeViews.push_back(blob<EdgeReservoirFields>(view));
    const nlohmann::json j = {{"config", nlohmann::json::parse(c.config)},
                              {"inputs", c.inputs},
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
                              {"reservoirs", blob<StoredReservoirFields>(c.reservoirs)},
                              {"edge_reservoirs", edgeViews},
                              {"history", history}};
    std::vector<uint8_t> body = nlohmann::json::to_cbor(j);
    const std::string sum = checksum(body);
    const std::vector<uint8_t> bytes = nlohmann::json::to_cbor({{"format", "psdr-restir checkpoint"},
                                                                {"version", kFormatVersion},
                                                                {"checksum", sum},
                                                                {"body", nlohmann::json::binary(std::move(body))}});
    writeTextFile(path, std::string(bytes.begin(), bytes.end()));
}

Checkpoint readCheckpoint(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) fail(file, "", "no checkpoint to resume from");
    const std::string s = readInputFile(path);
    try {
        const nlohmann::json envelope = nlohmann::json::from_cbor(std::vector<uint8_t>(s.begin(), s.end()));
        if (!envelope.is_object() || envelope.value("format", "") != "psdr-restir checkpoint" ||
            envelope.value("version", 0) != kFormatVersion)
            fail(file, "", "not a psdr-restir checkpoint of format version " + std::to_string(kFormatVersion));
        const nlohmann::json& body = envelope.at("body");
        if (!body.is_binary() || envelope.at("checksum") != checksum(body.get_binary()))
            corrupted(file, "its contents do not match its checksum");
        const nlohmann::json j = nlohmann::json::from_cbor(body.get_binary());
        Checkpoint c;
        c.config = j.at("config").dump();
        c.inputs = j.at("inputs").get<std::map<std::string, std::string>>();
        c.iteration = j.at("iteration").get<int>();
        c.burnedIn = j.at("burned_in").get<bool>();
        c.seconds = j.at("seconds").get<double>();
        c.skippedGradients = j.at("skipped_gradients").get<uint64_t>();
        c.parameters = unblob<float>(j.at("parameters"), file);
        c.previousParameters = unblob<float>(j.at("previous_parameters"), file);
        c.optimizer.m = unblob<double>(j.at("adam_m"), file);
        c.optimizer.v = unblob<double>(j.at("adam_v"), file);
        c.optimizer.step = j.at("optimizer_step").get<uint64_t>();
        c.reservoirs = unblob<StoredReservoir, StoredReservoirFields>(j.at("reservoirs"), file);
        if (c.reservoirs.size() != j.at("reservoir_count").get<size_t>())
            corrupted(file, "the reservoir count does not match");
        for (const nlohmann::json& view : j.at("edge_reservoirs"))
            c.edgeReservoirs.push_back(unblob<EdgeReservoir, EdgeReservoirFields>(view, file));
        for (const nlohmann::json& row : j.at("history")) {
            IterationRecord r{row.at("iteration").get<int>(),
                              row.at("loss").get<double>(),
                              row.at("seconds").get<double>(),
                              std::nullopt,
                              row.at("regularization").get<double>(),
                              TriangleIssues{row.at("flipped").get<size_t>(), row.at("degenerate").get<size_t>()}};
            if (row.contains("param_error")) r.paramError = row.at("param_error").get<double>();
            c.history.push_back(r);
        }
        return c;
    } catch (const nlohmann::json::exception&) {
        corrupted(file, "it does not parse");
    }
}

}  // namespace psdr
