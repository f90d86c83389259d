// Every saved fuzzing input — the corpora scripts/fuzz grew and the reproducers of what it found
// (tests/fuzz/corpus/<target>/, tests/fuzz/crashes/<target>/) — replayed through its target in
// the normal build: a reader that crashes, reports to a sanitizer or throws an unexpected
// exception on any of them fails here.

#include "targets/targets.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

namespace fs = std::filesystem;

namespace gouge::fuzz {
void PrintTo(const Named& t, std::ostream* os) {
    *os << t.name;
}  // test names, not bytes
}  // namespace gouge::fuzz

namespace {

class Replay : public ::testing::TestWithParam<gouge::fuzz::Named> {};

TEST_P(Replay, EverySavedInputIsReadWithoutACrash) {
    const gouge::fuzz::Named t = GetParam();
    int files = 0;
    for (const char* kind : {"corpus", "crashes"}) {
        const fs::path dir = fs::path(GOUGE_SOURCE_DIR) / "tests/fuzz" / kind / t.name;
        if (!fs::is_directory(dir)) continue;
        for (const auto& e : fs::directory_iterator(dir)) {
            std::ifstream in(e.path(), std::ios::binary);
            const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
            SCOPED_TRACE(e.path().string());
            EXPECT_NO_THROW(t.fn(bytes.data(), bytes.size()));
            ++files;
        }
    }
    EXPECT_GT(files, 0) << "no saved inputs for " << t.name;
}

INSTANTIATE_TEST_SUITE_P(Targets, Replay, ::testing::ValuesIn(gouge::fuzz::all),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
