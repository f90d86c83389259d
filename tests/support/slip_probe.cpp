// slip_probe: the C++ slips of orchestrator/measure/ on a series given as text, printed as JSON,
// for tests/reports/test_slip_parity.py to hold them equal to reports/regime.py's. Every number is
// printed with 17 significant digits: it reads back as the same double.
//
//   slip_probe < SERIES
//
// SERIES: lines "time mu". Prints [{"start": s, "end": e, "drop": d}, ...] of measure::slips,
// where d is the largest minus the smallest mu over start <= t <= end + 0.05 t0 (the report's
// slip drop).
// Exit 0, or 2 on bad usage or input.

#include "measure/slips.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace {

// The lines of stdin as rows of `width` numbers (strtod's syntax, so "nan" too); false when a
// line is not that.
bool read_rows(size_t width, std::vector<std::vector<double>>& rows) {
    std::string line;
    while (std::getline(std::cin, line)) {
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        std::vector<double> row;
        const char* at = line.c_str();
        for (;;) {
            char* end = nullptr;
            const double x = std::strtod(at, &end);
            if (end == at) break;
            row.push_back(x);
            at = end;
        }
        if (row.size() != width || at[std::strspn(at, " \t")] != '\0') return false;
        rows.push_back(std::move(row));
    }
    return true;
}

std::string exact(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

int print_slips() {
    std::vector<std::vector<double>> rows;
    if (!read_rows(2, rows)) return 2;
    std::vector<double> t, mu;
    for (const auto& row : rows) t.push_back(row[0]), mu.push_back(row[1]);
    const gouge::measure::SlipRule rule;
    std::cout << "[";
    const char* sep = "";
    for (const auto& [start, end] : gouge::measure::slips(t, mu, rule)) {
        double hi = -INFINITY, lo = INFINITY;
        for (size_t k = 0; k < t.size(); ++k)
            if (t[k] >= start && t[k] <= end + rule.within) {
                hi = std::max(hi, mu[k]);
                lo = std::min(lo, mu[k]);
            }
        std::cout << sep << "{\"start\": " << exact(start) << ", \"end\": " << exact(end)
                  << ", \"drop\": " << exact(hi - lo) << "}";
        sep = ", ";
    }
    std::cout << "]\n";
    return 0;
}

}  // namespace

int main(int argc, char**) {
    if (argc == 1) return print_slips();
    std::cerr << "usage: slip_probe < SERIES\n";
    return 2;
}
