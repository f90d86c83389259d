#include "observe/contact_groups.hpp"

#include <limits>

namespace gouge {

double SlipStickCount::ratio() const {
    return sticking > 0 ? static_cast<double>(slipping) / static_cast<double>(sticking)
                        : std::numeric_limits<double>::quiet_NaN();
}

ContactGroupCounts count_contact_groups(const Particles& p, const PairList& pairs,
                                        const ForceWorkspace& ws) {
    // Integer counts per ordered pair of kinds (exact in any order), then folded into groups.
    std::array<std::int64_t, kind_count * kind_count> slipping{}, touching{};
    ContactGroupCounts out{};
    if (static_cast<Index>(ws.pair_state.size()) != pairs.pair_count() ||
        pairs.start.size() != static_cast<size_t>(p.size()) + 1)
        return out;
    for (Index i = 0; i < p.size(); ++i) {
        const int ki = static_cast<int>(p.group[i].kind);
        for (Index k = pairs.owner_begin(i); k < pairs.owner_end(i); ++k) {
            const PairState s = ws.pair_state[k];
            const int row = ki * kind_count + static_cast<int>(p.group[pairs.partner[k]].kind);
            touching[row] += s != PairState::apart;
            slipping[row] += s == PairState::slipping;
        }
    }
    const auto fold = [&](Kind other) {
        const int a = material_row(Kind::gouge, other), b = material_row(other, Kind::gouge);
        SlipStickCount c;
        c.slipping = slipping[a] + (a != b ? slipping[b] : 0);
        c.sticking = touching[a] + (a != b ? touching[b] : 0) - c.slipping;
        return c;
    };
    out[0] = fold(Kind::gouge);
    out[1] = fold(Kind::hcp);
    out[2] = fold(Kind::roughness);
    out[3] = {out[1].slipping + out[2].slipping, out[1].sticking + out[2].sticking};
    return out;
}

}  // namespace gouge
