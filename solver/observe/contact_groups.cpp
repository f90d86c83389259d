#include "observe/contact_groups.hpp"

#include <limits>

namespace gouge {

double SlipStickCount::ratio() const {
    return sticking > 0 ? static_cast<double>(slipping) / static_cast<double>(sticking)
                        : std::numeric_limits<double>::quiet_NaN();
}

ContactCounts count_contacts(const PairList& pairs, const ForceWorkspace& ws) {
    ContactCounts c;
    const Index np = pairs.pair_count();
    if (static_cast<Index>(ws.pair_state.size()) != np ||
        static_cast<Index>(pairs.material.size()) != np)
        return c;
    const PairState* state = ws.pair_state.data();
    const std::uint8_t* row = pairs.material.data();
    for (Index k = 0; k < np; ++k) {
        c.touching[row[k]] += state[k] != PairState::apart;
        c.slipping[row[k]] += state[k] == PairState::slipping;
    }
    return c;
}

ContactCounts count_contacts(const PairList& pairs, const ForceWorkspace& ws,
                             const std::vector<std::uint8_t>& ghost) {
    ContactCounts c;
    const Index np = pairs.pair_count();
    if (static_cast<Index>(ws.pair_state.size()) != np ||
        static_cast<Index>(pairs.material.size()) != np)
        return c;
    for (Index k = 0; k < np; ++k) {
        if (ghost[static_cast<size_t>(pairs.owner[static_cast<size_t>(k)])] != 0) continue;
        const std::uint8_t row = pairs.material[static_cast<size_t>(k)];
        const PairState state = ws.pair_state[static_cast<size_t>(k)];
        c.touching[row] += state != PairState::apart;
        c.slipping[row] += state == PairState::slipping;
    }
    return c;
}

void add(ContactCounts& to, const ContactCounts& from) {
    for (size_t r = 0; r < to.touching.size(); ++r) {
        to.touching[r] += from.touching[r];
        to.slipping[r] += from.slipping[r];
    }
}

std::int64_t ContactCounts::contacts() const {
    std::int64_t n = 0;
    for (std::int64_t t : touching) n += t;
    return n;
}

SlipStickCount ContactCounts::with_gouge() const {
    SlipStickCount c;
    for (int a = 0; a < kind_count; ++a)
        for (int b = 0; b < kind_count; ++b) {
            if (a != static_cast<int>(Kind::gouge) && b != static_cast<int>(Kind::gouge)) continue;
            const int r = material_row(static_cast<Kind>(a), static_cast<Kind>(b));
            c.slipping += slipping[r];
            c.sticking += touching[r] - slipping[r];
        }
    return c;
}

ContactGroupCounts ContactCounts::groups() const {
    const auto fold = [&](Kind other) {
        const int a = material_row(Kind::gouge, other), b = material_row(other, Kind::gouge);
        SlipStickCount c;
        c.slipping = slipping[a] + (a != b ? slipping[b] : 0);
        c.sticking = touching[a] + (a != b ? touching[b] : 0) - c.slipping;
        return c;
    };
    ContactGroupCounts out;
    out[0] = fold(Kind::gouge);
    out[1] = fold(Kind::hcp);
    out[2] = fold(Kind::roughness);
    out[3] = {out[1].slipping + out[2].slipping, out[1].sticking + out[2].sticking};
    return out;
}

}  // namespace gouge
