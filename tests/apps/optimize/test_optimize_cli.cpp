// psdr-restir optimize as a user meets it: bad configs get one clear line naming the file and the
// field and leave no output; a good run writes loss.csv, snapshots, the report and an atomic
// checkpoint; --resume continues bit for bit; SIGTERM stops with a checkpoint and status 130.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>
#include "optimize_fixture.h"
#include "tests/support/cli_runner.h"

namespace psdr::test {
namespace {

CommandResult run(const std::string& arguments, const TempDir& dir) { return runCli(PSDR_CLI, arguments, dir); }

std::vector<std::string> lines(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

// Runs psdr-restir with `arguments` in the background, output discarded; returns its pid.
pid_t startInBackground(const std::string& arguments) {
    const std::string command = "exec " + std::string(PSDR_CLI) + " " + arguments + " >/dev/null 2>/dev/null";
    const pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    return pid;
}

// Sends SIGTERM and waits; returns the exit status (-1 when the process did not exit).
int stopWithSigterm(pid_t pid) {
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Waits (at most 30 s) until loss.csv has `rows` iterations.
void waitForRows(const std::filesystem::path& csv, size_t rows) {
    for (int wait = 0; wait < 600 && lines(csv).size() < rows + 1; ++wait)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

std::string optimize(const TempDir& dir, const nlohmann::json& config, const std::string& name, const std::string& out,
                     const std::string& extra = "") {
    return "optimize " + dir.write(name, config.dump(2)).string() + " -o " + (dir.path() / out).string() + " " + extra;
}

// Starts `config` with a million iterations into dir/out, one thread, in the background.
pid_t startLongRun(const TempDir& dir, nlohmann::json config) {
    config["iterations"] = 1000000;
    return startInBackground(optimize(dir, config, "long.json", "out", "--threads 1"));
}

TEST(OptimizeCli, BadConfigsGetOneClearLineAndNoOutput) {
    TempDir dir;
    const nlohmann::json good = writeCanvasProblem(dir);
    writeImage(Image(16, 16, Color(0.5f)), dir.path() / "small.exr");
    auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
        nlohmann::json c = good;
        edit(c);
        return c.dump();
    };
    auto targets = [](const char* file) {
        return [file](nlohmann::json& c) {
            c.erase("target_scene");
            c.erase("target_spp");
            c["targets"] = {file};
        };
    };
    auto rename = [](const char* name) {
        return [name](nlohmann::json& c) {
            c["parameters"][0]["name"] = name;
            c.erase("reference");
        };
    };
    const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
        {"malformed", "{\"scene\": ", "malformed JSON"},
        {"unknown_field", with([](auto& c) { c["iteratons"] = 5; }), "iteratons: unknown field"},
        {"unknown_parameter", with(rename("canvas.colour")),
         "parameters[0].name: canvas.colour: unknown parameter 'colour'"},
        {"unknown_material", with(rename("paint.albedo")),
         "parameters[0].name: paint.albedo: no material named 'paint'"},
        {"component_selector", with(rename("canvas.albedo.r")),
         "parameters[0].name: canvas.albedo.r: selects part of canvas.albedo; a parameter is optimised whole"},
        {"element_selector", with(rename("fill.translate[0]")),
         "parameters[0].name: fill.translate[0]: selects part of fill.translate"},
        {"target_size", with(targets("small.exr")), "targets[0]: image is 16x16 but camera 0 of the scene is 32x32"},
        {"missing_target", with(targets("nope.exr")), "targets[0]: file not found"},
        {"negative_lr", with([](auto& c) { c["parameters"][0]["lr"] = -0.1; }), "parameters[0].lr: must be positive"},
        {"zero_iterations", with([](auto& c) { c["iterations"] = 0; }), "iterations: must be in [1, "},
        {"unknown_term", with([](auto& c) {
             c["terms"] = {"interior", "sideways"};
         }),
         "terms[1]: unknown term 'sideways'"},
        {"edge_epsilon", with([](auto& c) { c["edge_epsilon"] = 1.0; }), "edge_epsilon: must lie in (0, 1)"},
        {"reference_size", with([](auto& c) { c["reference"]["canvas.albedo"] = "small.exr"; }),
         "reference.canvas.albedo: image is 16x16 but the texture is 8x8"},
        {"unknown_method", with([](auto& c) { c["method"] = "magic"; }), "method: unknown method 'magic'"},
        {"resolution_shape", with([](auto& c) { c["resolution"] = {64}; }), "resolution: expected [width, height]"},
        {"resolution_zero", with([](auto& c) {
             c["resolution"] = {64, 0};
         }),
         "resolution[1]: must be in [1, "},
        {"reuse_weights", with([](auto& c) {
             c["restir"] = {{"weights", "magic"}};
         }),
         "restir.weights: unknown reuse weights 'magic' (auto, algorithm3 or pairwise)"},
        {"reference_without_target_scene", with([&](auto& c) {
             targets("small.exr")(c);
             c["reference"]["canvas.albedo"] = "target_scene";
         }),
         "reference.canvas.albedo: \"target_scene\" needs a target scene"},
        {"laplacian_weights", with([](auto& c) {
             c["parameters"][0]["laplacian"] = {{"weight", 1}, {"weights", "harmonic"}};
         }),
         "parameters[0].laplacian.weights: unknown weights 'harmonic' (uniform or cotangent)"},
        {"laplacian_on_texture", with([](auto& c) {
             c["parameters"][0]["laplacian"] = {{"weight", 1}};
         }),
         "parameters[0].laplacian: only <shape>.vertices parameters have a mesh to smooth (got 'canvas.albedo')"},
        {"bound_beyond_float", with([](auto& c) { c["parameters"][0]["max"] = 1e39; }),
         "parameters[0].max: number is out of the float range"},
    };
    for (const auto& [name, text, expected] : cases) {
        const auto config = dir.write(name + ".json", text);
        const auto out = dir.path() / ("out_" + name);
        const CommandResult r = run("optimize " + config.string() + " -o " + out.string(), dir);
        EXPECT_EQ(r.exitCode, 1) << name;
        EXPECT_NE(r.stderrText.find(expected), std::string::npos) << name << ": " << r.stderrText;
        EXPECT_NE(r.stderrText.find(name + ".json"), std::string::npos) << name << ": " << r.stderrText;
        EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << name << ": " << r.stderrText;
        EXPECT_FALSE(std::filesystem::exists(out)) << name;
    }
    EXPECT_NE(
        run("optimize " + (dir.path() / "missing.json").string() + " -o " + (dir.path() / "o").string(), dir).exitCode,
        0);
    EXPECT_NE(run("optimize " + dir.write("ok.json", good.dump()).string() + " -o " + (dir.path() / "o").string() +
                      " --resume",
                  dir)
                  .exitCode,
              0);  // nothing to resume from
}

TEST(OptimizeCli, WritesLossCsvSnapshotsReportAndAnAtomicCheckpoint) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    config["iterations"] = 6;
    config["snapshot_every"] = 3;
    config["checkpoint_every"] = 2;
    const CommandResult r = run(optimize(dir, config, "config.json", "out"), dir);
    ASSERT_EQ(r.exitCode, 0) << r.stderrText;
    EXPECT_NE(r.stderrText.find("report: " + (dir.path() / "out" / "index.html").string()), std::string::npos)
        << r.stderrText;
    const std::filesystem::path out = dir.path() / "out";
    const std::vector<std::string> csv = lines(out / "loss.csv");
    ASSERT_EQ(csv.size(), 7u);
    EXPECT_EQ(csv[0], "iteration,loss,seconds,param_error");
    EXPECT_EQ(csv[1].rfind("0,", 0), 0u);
    EXPECT_EQ(csv[6].rfind("5,", 0), 0u);
    for (const char* file :
         {"index.html", "loss.svg", "params.json", "config.json", "checkpoint.cbor", "targets/view0.exr",
          "reference/canvas.albedo.png", "snapshots/000003/view0.png", "snapshots/000006/view0.png",
          "snapshots/000006/canvas.albedo.png", "snapshots/000006/canvas.albedo.exr", "snapshots/000000/view0.png",
          "parameters.csv", "plots/parameter_error.svg"})
        EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
    const Image view = readImage(out / "snapshots/000006/view0.png");
    EXPECT_EQ(view.width(), 3 * 32 + 4);  // rendered | target | difference
    EXPECT_EQ(readImage(out / "snapshots/000006/canvas.albedo.exr").width(), 8);
    for (const auto& entry : std::filesystem::recursive_directory_iterator(out))
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();

    // A rerun with --overwrite renders nothing new for the targets: they are cached in OUTDIR.
    const auto stamp = std::filesystem::last_write_time(out / "targets/view0.exr");
    ASSERT_EQ(run(optimize(dir, config, "config.json", "out", "--overwrite"), dir).exitCode, 0);
    EXPECT_EQ(std::filesystem::last_write_time(out / "targets/view0.exr"), stamp);
}

// N iterations in one go and N/2 + --resume + N/2 give bit-identical parameters and losses (one
// thread: gradient reduction across threads is not bit-deterministic).
TEST(OptimizeCli, ResumeContinuesBitForBit) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    config["iterations"] = 8;
    config["batch"] = 1;
    ASSERT_EQ(run(optimize(dir, config, "full.json", "full", "--threads 1"), dir).exitCode, 0);
    nlohmann::json half = config;
    half["iterations"] = 4;
    ASSERT_EQ(run(optimize(dir, half, "half.json", "split", "--threads 1"), dir).exitCode, 0);
    const CommandResult resumed = run(optimize(dir, config, "rest.json", "split", "--threads 1 --resume"), dir);
    ASSERT_EQ(resumed.exitCode, 0) << resumed.stderrText;

    const Image a = readImage(dir.path() / "full/snapshots/000008/canvas.albedo.exr");
    const Image b = readImage(dir.path() / "split/snapshots/000008/canvas.albedo.exr");
    ASSERT_EQ(a.pixelCount(), b.pixelCount());
    for (size_t i = 0; i < a.pixelCount(); ++i) EXPECT_EQ(a[i], b[i]) << i;
    const std::vector<std::string> csvA = lines(dir.path() / "full/loss.csv"),
                                   csvB = lines(dir.path() / "split/loss.csv");
    ASSERT_EQ(csvA.size(), 9u);
    ASSERT_EQ(csvB.size(), 9u);
    auto withoutSeconds = [](const std::string& row) {  // iteration,loss,seconds,param_error
        const size_t second = row.find(',', row.find(',') + 1), third = row.find(',', second + 1);
        return row.substr(0, second) + row.substr(third);
    };
    for (size_t i = 1; i < csvA.size(); ++i) EXPECT_EQ(withoutSeconds(csvA[i]), withoutSeconds(csvB[i])) << i;
    // parameters.csv continues across the resume: the rows of the run in one go, iterations 0 to 8.
    const std::vector<std::string> paramsA = lines(dir.path() / "full/parameters.csv");
    EXPECT_EQ(paramsA.size(), 10u);
    EXPECT_EQ(paramsA, lines(dir.path() / "split/parameters.csv"));

    // Only the run length and output cadence may change on resume.
    nlohmann::json changed = config;
    changed["parameters"][0]["lr"] = 0.01;
    const CommandResult refused = run(optimize(dir, changed, "changed.json", "split", "--resume"), dir);
    EXPECT_EQ(refused.exitCode, 1);
    EXPECT_NE(refused.stderrText.find("changed.json: parameters: differs from the checkpoint's config"),
              std::string::npos)
        << refused.stderrText;
}

// parameters.csv has every non-texture parameter's values and each referenced parameter's RMSE at
// the start of every iteration; the report plots them and shows the snapshots behind a slider.
TEST(OptimizeCli, TheReportFollowsEveryParameter) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    config["iterations"] = 3;
    config["snapshot_every"] = 2;
    config["parameters"].push_back({{"name", "spot.radiance"}, {"lr", 1.0}});
    config["parameters"].push_back({{"name", "fill.translate"}, {"lr", 0.01}});
    config["reference"]["spot.radiance"] = {160, 150, 140};
    config["reference"]["fill.translate"] = "target_scene";
    const CommandResult r = run(optimize(dir, config, "config.json", "out"), dir);
    ASSERT_EQ(r.exitCode, 0) << r.stderrText;
    const std::filesystem::path out = dir.path() / "out";
    const std::vector<std::string> csv = lines(out / "parameters.csv");
    ASSERT_EQ(csv.size(), 5u);  // the header and iterations 0 to 3
    EXPECT_EQ(
        csv[0],
        "iteration,spot.radiance.r,spot.radiance.g,spot.radiance.b,fill.translate.x,fill.translate.y,fill.translate.z,"
        "canvas.albedo.rmse,spot.radiance.rmse,fill.translate.rmse");
    // The start: radiance 150 against (160, 150, 140), RMSE sqrt(200 / 3); fill at its true place.
    EXPECT_EQ(csv[1].rfind("0,150,150,150,0,0,2.5,", 0), 0u) << csv[1];
    EXPECT_NE(csv[1].find(",8.16496581,0"), std::string::npos) << csv[1];
    EXPECT_EQ(csv[4].rfind("3,", 0), 0u);
    for (const char* file : {"plots/spot.radiance.svg", "plots/fill.translate.svg", "plots/parameter_error.svg"}) {
        std::ifstream in(out / file);
        const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        EXPECT_NE(svg.find("<title>"), std::string::npos) << file;
    }
    std::ifstream in(out / "index.html");
    const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* part :
         {"src=\"plots/spot.radiance.svg\"", "src=\"plots/parameter_error.svg\"", "id=\"snapshot\" min=\"0\" max=\"2\"",
          "const snapshots = [\"000000\", \"000002\", \"000003\"]",
          "<td>spot.radiance</td><td>150, 150, 150 (iteration 0)</td>"})
        EXPECT_NE(html.find(part), std::string::npos) << part;
}

TEST(OptimizeCli, SigtermWritesACheckpointAndExitsWith130) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    const pid_t pid = startLongRun(dir, config);
    ASSERT_GE(pid, 0);
    const std::filesystem::path csv = dir.path() / "out" / "loss.csv";
    waitForRows(csv, 3);
    EXPECT_EQ(stopWithSigterm(pid), 130);
    const size_t done = lines(csv).size() - 1;
    EXPECT_GE(done, 3u);
    ASSERT_TRUE(std::filesystem::exists(dir.path() / "out" / "checkpoint.cbor"));

    config["iterations"] = int(done) + 2;
    const CommandResult resumed = run(optimize(dir, config, "long.json", "out", "--resume"), dir);
    ASSERT_EQ(resumed.exitCode, 0) << resumed.stderrText;
    EXPECT_EQ(lines(csv).size(), done + 3);
}

// A second run into a directory another run is writing to fails at once (flock on OUTDIR/.lock),
// and leaves the first run's files alone.
TEST(OptimizeCli, ASecondRunIntoALockedDirectoryFails) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    const pid_t pid = startLongRun(dir, config);
    ASSERT_GE(pid, 0);
    waitForRows(dir.path() / "out" / "loss.csv", 1);
    config["iterations"] = 2;
    for (const char* flags : {"--overwrite", "--resume", ""}) {
        const CommandResult second = run(optimize(dir, config, "short.json", "out", flags), dir);
        EXPECT_EQ(second.exitCode, 1) << flags;
        EXPECT_NE(second.stderrText.find("another psdr-restir optimize is writing to this directory"),
                  std::string::npos)
            << flags << ": " << second.stderrText;
    }
    EXPECT_EQ(stopWithSigterm(pid), 130);
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "checkpoint.cbor"));
}

// A directory with a previous run's files needs --resume or --overwrite; --overwrite removes that
// run's outputs (its later snapshots included) but keeps the target cache, and refuses a
// directory that holds anything else. -o may not be the config's own directory.
TEST(OptimizeCli, NonEmptyOutputNeedsResumeOrOverwrite) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    config["iterations"] = 4;
    config["snapshot_every"] = 1;
    const std::filesystem::path out = dir.path() / "out";
    ASSERT_EQ(run(optimize(dir, config, "config.json", "out"), dir).exitCode, 0);
    ASSERT_TRUE(std::filesystem::exists(out / "snapshots/000004"));
    const auto stamp = std::filesystem::last_write_time(out / "targets/view0.exr");

    config["iterations"] = 2;
    const CommandResult again = run(optimize(dir, config, "config.json", "out"), dir);
    EXPECT_EQ(again.exitCode, 1);
    EXPECT_NE(again.stderrText.find("out: -o: is not empty"), std::string::npos) << again.stderrText;
    EXPECT_NE(again.stderrText.find("--resume"), std::string::npos) << again.stderrText;
    EXPECT_EQ(std::count(again.stderrText.begin(), again.stderrText.end(), '\n'), 1) << again.stderrText;
    EXPECT_TRUE(std::filesystem::exists(out / "snapshots/000004"));
    EXPECT_EQ(run(optimize(dir, config, "config.json", "out", "--resume --overwrite"), dir).exitCode, 1);

    ASSERT_EQ(run(optimize(dir, config, "config.json", "out", "--overwrite"), dir).exitCode, 0);
    EXPECT_TRUE(std::filesystem::exists(out / "snapshots/000002"));
    EXPECT_FALSE(std::filesystem::exists(out / "snapshots/000003"));
    EXPECT_FALSE(std::filesystem::exists(out / "snapshots/000004"));
    EXPECT_EQ(lines(out / "loss.csv").size(), 3u);
    EXPECT_EQ(std::filesystem::last_write_time(out / "targets/view0.exr"), stamp);

    dir.write("out/notes.txt", "mine");
    const CommandResult foreign = run(optimize(dir, config, "config.json", "out", "--overwrite"), dir);
    EXPECT_EQ(foreign.exitCode, 1);
    EXPECT_NE(foreign.stderrText.find("holds 'notes.txt', which psdr-restir optimize does not write"),
              std::string::npos)
        << foreign.stderrText;
    EXPECT_TRUE(std::filesystem::exists(out / "notes.txt"));
    EXPECT_TRUE(std::filesystem::exists(out / "checkpoint.cbor"));

    const std::string original = config.dump(2);
    const CommandResult own =
        run("optimize " + (dir.path() / "config.json").string() + " -o " + dir.path().string() + " --overwrite", dir);
    EXPECT_EQ(own.exitCode, 1);
    EXPECT_NE(own.stderrText.find("-o: is the config's own directory"), std::string::npos) << own.stderrText;
    std::ifstream kept(dir.path() / "config.json");
    EXPECT_EQ(std::string((std::istreambuf_iterator<char>(kept)), std::istreambuf_iterator<char>()), original);
}

// --resume refuses a checkpoint whose inputs changed (the scene file, a file the scene refers
// to) or whose bytes were damaged, naming which; with the inputs restored it resumes.
TEST(OptimizeCli, ResumeRefusesChangedInputsAndACorruptedCheckpoint) {
    TempDir dir;
    nlohmann::json config = writeCanvasProblem(dir);
    config["iterations"] = 2;
    ASSERT_EQ(run(optimize(dir, config, "config.json", "out", "--threads 1"), dir).exitCode, 0);
    config["iterations"] = 3;
    auto resume = [&] { return run(optimize(dir, config, "config.json", "out", "--threads 1 --resume"), dir); };
    auto expectRefused = [&](const std::string& expected) {
        const CommandResult r = resume();
        EXPECT_EQ(r.exitCode, 1) << expected;
        EXPECT_NE(r.stderrText.find(expected), std::string::npos) << r.stderrText;
        EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << r.stderrText;
    };

    const std::string scene = canvasScene("start.exr").dump(2);
    nlohmann::json brighter = canvasScene("start.exr");
    brighter["shapes"][2]["emitter"]["radiance"] = {151, 150, 150};
    dir.write("scene.json", brighter.dump(2));
    expectRefused("config.json: scene: " + (dir.path() / "scene.json").string() +
                  " changed since the checkpoint was written");
    dir.write("scene.json", scene);

    writeImage(Image(8, 8, Color(0.25f)), dir.path() / "start.exr");
    expectRefused("config.json: scene: a file the scene refers to (mesh, texture, environment map, include) changed");
    writeImage(Image(8, 8, Color(0.5f)), dir.path() / "start.exr");

    const std::filesystem::path checkpoint = dir.path() / "out" / "checkpoint.cbor";
    std::string bytes;
    {
        std::ifstream in(checkpoint, std::ios::binary);
        bytes.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    }
    std::string flipped = bytes;
    flipped[flipped.size() / 2] ^= 0x10;
    std::ofstream(checkpoint, std::ios::binary) << flipped;
    expectRefused("checkpoint.cbor: the checkpoint is corrupted (its contents do not match its checksum)");
    std::ofstream(checkpoint, std::ios::binary) << bytes;

    const CommandResult resumed = resume();
    EXPECT_EQ(resumed.exitCode, 0) << resumed.stderrText;
    EXPECT_EQ(lines(dir.path() / "out" / "loss.csv").size(), 4u);
}

}  // namespace
}  // namespace psdr::test
