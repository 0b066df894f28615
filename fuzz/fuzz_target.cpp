// One libFuzzer target per loader: PSDR_FUZZ_LOADER (set by fuzz/CMakeLists.txt) names it.
#include "fuzz/fuzz_loaders.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const psdr::fuzz::Loader loader = psdr::fuzz::parseLoader(PSDR_FUZZ_LOADER);
    psdr::fuzz::load(loader, std::span(data, size));
    return 0;
}
