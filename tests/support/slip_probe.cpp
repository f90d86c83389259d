// slip_probe: the C++ measures of orchestrator/measure/ on a series given as text, printed as
// JSON, for tests/reports/test_slip_parity.py to hold them equal to their Python twins in
// reports/. Every number is printed with 17 significant digits: it reads back as the same double.
//
//   slip_probe slips < SERIES       SERIES: lines "time mu"; prints
//                                   [{"start": s, "end": e, "drop": d}, ...] of measure::slips,
//                                   where d is the largest minus the smallest mu over
//                                   start <= t <= end + 0.05 t0 (the report's slip drop)
//   slip_probe thresholds < ROWS    ROWS: lines "pressure_mpa vibration_index t_prime amplitude
//                                   twin friction_deficit energy_release" (twin 0: not a twin;
//                                   nan for a measure not measured); prints
//                                   [{"pressure_mpa", "vibration_index" (null: over the median of
//                                   the times), "measure", "twins", "floor", "amplitude"}, ...]
//                                   of measure::thresholds, a number not finite as null
// Exit 0, or 2 on bad usage or input.

#include "measure/slips.hpp"
#include "measure/thresholds.hpp"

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

std::string exact_or_null(double x) {
    return std::isfinite(x) ? exact(x) : "null";
}

int print_thresholds() {
    std::vector<std::vector<double>> numbers;
    if (!read_rows(7, numbers)) return 2;
    std::vector<gouge::measure::WeakeningRow> rows;
    for (const auto& n : numbers)
        rows.push_back(
            {n[0], static_cast<int>(n[1]), n[2], n[3], static_cast<int>(n[4]), n[5], n[6]});
    std::cout << "[";
    const char* sep = "";
    for (const gouge::measure::Threshold& x : gouge::measure::thresholds(rows)) {
        std::cout << sep << "{\"pressure_mpa\": " << exact(x.pressure_mpa)
                  << ", \"vibration_index\": "
                  << (x.vibration_index ? std::to_string(*x.vibration_index) : "null")
                  << ", \"measure\": \"" << x.measure << "\", \"twins\": " << x.twins
                  << ", \"floor\": " << exact_or_null(x.floor)
                  << ", \"amplitude\": " << (x.amplitude ? exact(*x.amplitude) : "null") << "}";
        sep = ", ";
    }
    std::cout << "]\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "slips" && argc == 2) return print_slips();
    if (mode == "thresholds" && argc == 2) return print_thresholds();
    std::cerr << "usage: slip_probe slips < SERIES | slip_probe thresholds < ROWS\n";
    return 2;
}
