#pragma once
// Time series in columns, one row per sample. Column names are fixed when the series is made.

#include "core/errors.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace gouge {

struct Series {
    std::vector<std::string> names;
    std::vector<std::vector<double>> columns;

    explicit Series(std::vector<std::string> column_names = {})
        : names(std::move(column_names)), columns(names.size()) {}

    size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
    void append(const std::vector<double>& row) {
        for (size_t c = 0; c < columns.size(); ++c) columns[c].push_back(row[c]);
    }
    const std::vector<double>& column(const std::string& name) const {
        for (size_t c = 0; c < names.size(); ++c)
            if (names[c] == name) return columns[c];
        throw ConfigError("series has no column '" + name + "'");
    }
    // Keeps the rows with index < n (used when a restart continues a stored series).
    void truncate(size_t n) {
        for (auto& c : columns) c.resize(std::min(n, c.size()));
    }
};

}  // namespace gouge
