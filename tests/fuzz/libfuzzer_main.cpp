// One libFuzzer executable per target (scripts/fuzz): GOUGE_FUZZ_TARGET names the function.

#include "targets/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    gouge::fuzz::GOUGE_FUZZ_TARGET(data, size);
    return 0;
}
