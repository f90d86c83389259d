#pragma once
// What this process has sent to the other ranks of a run spread over ranks, by purpose: the
// figures of the scaling measurements (bench/ranks.cpp, docs/scaling.md). Counted where the
// messages are sent (ghost exchange, ordered gathers, reductions, migration); read by the
// benches only, never by a run.
//
// A collective counts what this rank contributes to every other rank (an all-gather of b bytes
// over R ranks counts b (R - 1)), the volume a naive algorithm moves.

#include <cstdint>

namespace gouge::domain {

enum class Purpose : int { ghosts, set_sums, agreement, samples, rebuild, checkpoints, other };
constexpr int purpose_count = 7;
const char* purpose_name(Purpose p);

struct Traffic {
    std::int64_t bytes[purpose_count] = {};
    std::int64_t messages[purpose_count] = {};
};

// This process's counts since it started or since reset_traffic().
const Traffic& traffic();
void reset_traffic();
// Adds to the current purpose (other, unless a PurposeScope says).
void count_sent(std::int64_t bytes, std::int64_t messages);
// A collective in which this rank sends `bytes` to each of the other ranks - 1.
void count_to_every_rank(int ranks, std::int64_t bytes);

// The purpose of what is sent while it lives (they nest: the innermost counts).
class PurposeScope {
public:
    explicit PurposeScope(Purpose p);
    ~PurposeScope();
    PurposeScope(const PurposeScope&) = delete;
    PurposeScope& operator=(const PurposeScope&) = delete;

private:
    Purpose previous_;
};

}  // namespace gouge::domain
