#include "measure/slips.hpp"

#include "measure/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::measure {

std::vector<std::pair<double, double>> slips(const std::vector<double>& t,
                                             const std::vector<double>& mu, SlipRule rule) {
    std::vector<std::pair<double, double>> events;
    const size_t n = std::min(t.size(), mu.size());
    size_t i = 0;
    while (i + 1 < n) {
        size_t j = i;  // the last sample within `within` after i
        while (j + 1 < n && t[j + 1] <= t[i] + rule.within + time_slack) ++j;
        size_t k = i;
        for (size_t q = i; q <= j; ++q)
            if (mu[q] < mu[k]) k = q;
        if (!(mu[i] - mu[k] > rule.drop)) {
            ++i;
            continue;
        }
        size_t a = i;  // the first sample within `within` before i
        while (a > 0 && t[a - 1] >= t[i] - rule.within - time_slack) --a;
        size_t start = a;  // the peak before the fall: the largest mu up to the drop's bottom
        for (size_t q = a; q <= k; ++q)
            if (mu[q] > mu[start]) start = q;
        size_t end = k;
        while (end + 1 < n && mu[end + 1] <= mu[end]) ++end;
        if (!events.empty() && t[start] - events.back().second < rule.merge)
            events.back().second = t[end];
        else
            events.emplace_back(t[start], t[end]);
        i = end + 1;
    }
    return events;
}

double next_slip(const Series& s, double from, SlipRule rule) {
    for (const auto& [start, end] : slips(s.column("time"), s.column("mu"), rule))
        if (start >= from) return start;
    return NAN;
}

}  // namespace gouge::measure
