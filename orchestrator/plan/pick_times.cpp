#include "plan/pick_times.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::plan {

PickResult pick_vibration_times(const Series& ref, double t_from, double t_to, int count) {
    PickResult out;
    const auto& t = ref.column("time");
    const auto& mu = ref.column("mu");
    const auto& k = ref.column("kinetic_energy");
    std::vector<size_t> in;
    for (size_t i = 0; i < t.size(); ++i)
        if (t[i] >= t_from && t[i] <= t_to && std::isfinite(mu[i])) in.push_back(i);
    if (in.empty() || count <= 0) return out;
    std::vector<double> ks;
    for (size_t i : in) ks.push_back(k[i]);
    std::nth_element(ks.begin(), ks.begin() + ks.size() / 2, ks.end());
    const double threshold = 10.0 * ks[ks.size() / 2];
    std::vector<double> slip_times;
    for (size_t i : in)
        if (k[i] > threshold && (slip_times.empty() || t[i] - slip_times.back() > 0.05))
            slip_times.push_back(t[i]);
    out.slips = static_cast<int>(slip_times.size());
    out.stick_slip = out.slips >= 2;
    if (!out.stick_slip) {
        for (int n = 0; n < count; ++n)
            out.times.push_back(t_from + (t_to - t_from) * (n + 0.5) / count);
        return out;
    }
    std::vector<std::pair<double, double>> cand;  // (mu, t)
    for (size_t i : in) {
        bool ok = true;
        for (double s : slip_times)
            if (t[i] > s - 0.15 && t[i] < s + 0.1) ok = false;
        if (ok) cand.emplace_back(mu[i], t[i]);
    }
    std::sort(cand.begin(), cand.end());
    for (int n = 0; n < count && !cand.empty(); ++n) {
        const size_t target = static_cast<size_t>((n + 0.5) / count * cand.size());
        // nearest candidate to the quantile that keeps 0.2 t0 from the times already chosen
        for (size_t off = 0; off < cand.size(); ++off) {
            bool placed = false;
            for (int sign : {1, -1}) {
                const long idx = static_cast<long>(target) + sign * static_cast<long>(off);
                if (idx < 0 || idx >= static_cast<long>(cand.size())) continue;
                const double tc = cand[idx].second;
                bool far = true;
                for (double c : out.times) far = far && std::abs(c - tc) >= 0.2;
                if (far) {
                    out.times.push_back(tc);
                    placed = true;
                    break;
                }
            }
            if (placed) break;
        }
    }
    std::sort(out.times.begin(), out.times.end());
    return out;
}

}  // namespace gouge::plan
