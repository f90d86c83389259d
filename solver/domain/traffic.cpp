#include "domain/traffic.hpp"

namespace gouge::domain {

namespace {
Traffic counts;
Purpose current = Purpose::other;
}  // namespace

const char* purpose_name(Purpose p) {
    switch (p) {
    case Purpose::ghosts:
        return "ghosts";
    case Purpose::set_sums:
        return "set_sums";
    case Purpose::agreement:
        return "agreement";
    case Purpose::samples:
        return "samples";
    case Purpose::rebuild:
        return "rebuild";
    case Purpose::checkpoints:
        return "checkpoints";
    case Purpose::other:
        return "other";
    }
    return "other";
}

const Traffic& traffic() {
    return counts;
}

void reset_traffic() {
    counts = Traffic{};
}

void count_sent(std::int64_t bytes, std::int64_t messages) {
    counts.bytes[static_cast<int>(current)] += bytes;
    counts.messages[static_cast<int>(current)] += messages;
}

void count_to_every_rank(int ranks, std::int64_t bytes) {
    count_sent(bytes * (ranks - 1), ranks - 1);
}

PurposeScope::PurposeScope(Purpose p) : previous_(current) {
    current = p;
}

PurposeScope::~PurposeScope() {
    current = previous_;
}

}  // namespace gouge::domain
