// psdr-restir render: forward rendering of a scene to an image (or F frames with temporal reuse).
#include <psdr/apps/cli_support.h>
#include <psdr/core/parallel.h>
#include <psdr/core/progress.h>
#include <psdr/core/resources.h>

namespace psdr::cli {

int runRender(const RenderArgs& args) {
    checkOutputs(args);
    const RenderOptions options = renderOptions(args);
    SequenceOptions sequence = sequenceOptions(args);
    const ThreadLimit threads(args.threads);

    Timer loadTimer;
    const auto loaded = loadDifferentiableScene(args, {});
    DifferentiableScene& scene = *loaded;
    const double secondsLoad = loadTimer.seconds();
    warnAboutIdleOptions(args);

    ProgressLog progress("render", size_t(args.burnIn + args.frames), "frame");
    sequence.onFrame = [&] { progress.unitDone(); };
    const SequenceResult frames = renderSequence(scene, options, sequence);
    writeFrames(args, frames);
    writeStats(args, secondsLoad, frames);
    return 0;
}

}  // namespace psdr::cli
