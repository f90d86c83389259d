#include "plan/pick_times.hpp"

#include "measure/slips.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::plan {

namespace {

constexpr double kAfterSlip = 0.1, kBeforeSlip = 0.15, kApart = 0.2;  // t0

using Candidates = std::vector<std::pair<double, double>>;  // (mu, t), sorted by mu

// Appends up to n times from `cand` at the (k + 1/2)/n quantiles of mu, each the nearest
// candidate to its quantile that keeps kApart from every time already in `times`.
int take_at_quantiles(const Candidates& cand, int n, std::vector<double>& times) {
    int taken = 0;
    for (int k = 0; k < n && !cand.empty(); ++k) {
        const long target = static_cast<long>((k + 0.5) / n * cand.size());
        for (long off = 0; off < static_cast<long>(cand.size()); ++off) {
            bool placed = false;
            for (long idx : {target + off, target - off}) {
                if (idx < 0 || idx >= static_cast<long>(cand.size())) continue;
                const double tc = cand[idx].second;
                bool far = true;
                for (double c : times) far = far && std::abs(c - tc) >= kApart;
                if (far) {
                    times.push_back(tc);
                    placed = true;
                    break;
                }
            }
            if (placed) {
                ++taken;
                break;
            }
        }
    }
    return taken;
}

}  // namespace

PickResult pick_vibration_times(const Series& ref, double t_from, double t_to,
                                const PickRule& rule) {
    PickResult out;
    const auto& t = ref.column("time");
    const auto& mu = ref.column("mu");
    std::vector<size_t> in;
    for (size_t i = 0; i < t.size(); ++i)
        if (t[i] >= t_from && t[i] <= t_to && std::isfinite(mu[i])) in.push_back(i);
    if (in.empty() || rule.count <= 0) return out;
    // Slips over the whole series: one that starts just after t_to still bounds the last stick.
    const auto slips = measure::slips(t, mu);
    size_t inside = 0;
    for (const auto& [start, end] : slips) inside += start >= t_from && start <= t_to;
    out.slips = static_cast<int>(inside);
    out.stick_slip = out.slips >= 2;
    if (!out.stick_slip) {
        for (int n = 0; n < rule.count; ++n)
            out.times.push_back(t_from + (t_to - t_from) * (n + 0.5) / rule.count);
        return out;
    }
    Candidates all, before;
    size_t next = 0;  // the first slip that has not ended by kAfterSlip before t[i]
    for (size_t i : in) {
        while (next < slips.size() && slips[next].second + kAfterSlip <= t[i]) ++next;
        if (next < slips.size() && t[i] > slips[next].first - kBeforeSlip) continue;
        all.emplace_back(mu[i], t[i]);
        const double lead = next < slips.size() ? slips[next].first - t[i] : INFINITY;
        if (lead >= rule.lead_min && lead <= rule.lead_max) before.emplace_back(mu[i], t[i]);
    }
    std::sort(all.begin(), all.end());
    std::sort(before.begin(), before.end());
    const int n_before = std::clamp(rule.before_slip, 0, rule.count);
    out.before_slip = take_at_quantiles(before, n_before, out.times);
    take_at_quantiles(all, rule.count - out.before_slip, out.times);
    std::sort(out.times.begin(), out.times.end());
    return out;
}

OnlinePart online_part(double t_from, double t_to, int count, int k) {
    const double length = (t_to - t_from) / std::max(1, count);
    const double to = t_from + (k + 1) * length;
    return {t_from + k * length, to, to + online_lookahead};
}

double pick_online(const Series& reference, const OnlinePart& part) {
    Series cut = reference;
    const auto& t = cut.column("time");
    const auto end = std::upper_bound(t.begin(), t.end(), part.decided_at + 1e-12);
    cut.truncate(static_cast<size_t>(end - t.begin()));
    const PickResult picked = pick_vibration_times(cut, part.from, part.to, PickRule{1});
    return picked.times.empty() ? NAN : picked.times.front();
}

}  // namespace gouge::plan
