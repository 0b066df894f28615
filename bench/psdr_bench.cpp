// psdr-bench: PT (B.1), RIS (B.2) and ReSTIR compared by error at equal time (the benchmark
// contract of docs/design.md): the image suites (forward images and derivative images,
// image_suites.h) and the inverse-rendering comparisons (inverse_suite.h). Writes
// DIR/results.jsonl and DIR/report.md.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

#include <psdr/core/atomic_file.h>
#include <psdr/core/error.h>
#include <psdr/core/resources.h>
#include "bench/image_suites.h"
#include "bench/inverse_suite.h"

namespace psdr {
namespace {

int runBench(const std::string& mode, const std::filesystem::path& dir, const std::vector<std::string>& only) {
    const bool quick = mode == "quick";
    const bench::SuiteSettings images =
        quick ? bench::SuiteSettings{64, 6, 2, 2, 1, {1, 2, 4}, {0.5, 1.0, 2.0}}
              : bench::SuiteSettings{128, 16, 4, 4, 4, {1, 2, 4, 8}, {0.35, 0.7, 1.4, 2.8}};
    const bench::InverseSettings inverse =
        quick ? bench::InverseSettings{64, 1.0, 2} : bench::InverseSettings{128, 2.0, 3};
    std::filesystem::create_directories(dir);
    Timer total;
    bench::Report report;
    bench::runImageSuites(images, dir, report, only);
    // The inverse-rendering comparisons take longer than the rest of the quick suite together: in
    // quick mode they run only when named.
    if (!quick || !only.empty()) bench::runInverseSuites(inverse, dir, report, only);
    writeTextFile(dir / "results.jsonl", report.jsonl);
    char footer[128];
    std::snprintf(footer, sizeof footer, "Total bench time %.1f s.\n", total.seconds());
    const std::string summary =
        report.summary.empty() ? ""
                               : "## Summary\n\nEach variant's error at the suite's common time over the anchor's "
                                 "(> 1: the anchor has the lower error).\n\n| suite | anchor | error / anchor's |\n"
                                 "|---|---|---|\n" +
                                     report.summary + "\n";
    const std::string text = "# psdr-bench " + mode + "\n\n" + summary + report.markdown + footer;
    writeTextFile(dir / "report.md", text);
    std::printf("%s", text.c_str());
    return 0;
}

}  // namespace
}  // namespace psdr

int main(int argc, char** argv) {
    CLI::App app{"psdr-bench: PT vs RIS vs ReSTIR, error at equal time"};
    app.require_subcommand(1);
    std::string out = "bench-out";
    std::vector<std::string> only;
    for (const char* mode : {"quick", "full"}) {
        CLI::App* sub =
            app.add_subcommand(mode, std::string(mode) == "quick" ? "A few minutes on 2 cores" : "The full suite");
        sub->add_option("--out", out, "Output directory (results.jsonl, report.md, cached references)")
            ->capture_default_str();
        std::vector<std::string> suites = psdr::bench::imageSuiteNames();
        for (const std::string& name : psdr::bench::inverseSuiteNames()) suites.push_back(name);
        sub->add_option("--only", only, "Run only these suites")->check(CLI::IsMember(suites));
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        return psdr::runBench(app.get_subcommands().front()->get_name(), out, only);
    } catch (const psdr::Error& e) {
        std::fprintf(stderr, "psdr-bench: error: %s\n", e.what());
        return 1;
    }
}
