#pragma once
// Cells of a db::Table read as numbers and written from them, for the readings' tables.

#include "db/store.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <variant>

namespace gouge::measure {

inline double number(const db::Value& v) {  // NaN for NULL or text
    if (const auto* d = std::get_if<double>(&v)) return *d;
    if (const auto* n = std::get_if<std::int64_t>(&v)) return static_cast<double>(*n);
    return NAN;
}

inline std::string text(const db::Value& v) {  // empty for anything but text
    const auto* s = std::get_if<std::string>(&v);
    return s ? *s : std::string();
}

inline bool is_null(const db::Value& v) {
    return std::holds_alternative<std::nullptr_t>(v);
}

}  // namespace gouge::measure
