#include "io/json_reader.hpp"

#include "core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gouge {

namespace {
std::string show(const nlohmann::json& v) {
    std::string s = v.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}
std::string with_unit(const std::string& text, const std::string& unit) {
    return unit.empty() ? text : text + " (" + unit + ")";
}
}  // namespace

nlohmann::json JsonReader::parse(const std::string& text) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // syntax, and numbers out of range (1e400)
        errors_.push_back(file_ + ": not valid JSON: " + e.what());
        return nullptr;
    }
}

void JsonReader::error(const std::string& path, const nlohmann::json& value,
                       const std::string& expected) {
    errors_.push_back(file_ + ": " + path + " = " + show(value) + ": " + expected);
}

void JsonReader::error(const std::string& path, const std::string& message) {
    errors_.push_back(file_ + ": " + (path.empty() ? "/" : path) + ": " + message);
}

void JsonReader::finish() const {
    if (errors_.empty()) return;
    std::ostringstream all;
    for (size_t i = 0; i < errors_.size(); ++i) all << (i ? "\n" : "") << errors_[i];
    throw ConfigError(all.str());
}

bool JsonReader::object(const nlohmann::json& obj, const std::string& path,
                        const std::set<std::string>& allowed) {
    if (!obj.is_object()) {
        error(path.empty() ? "/" : path, obj, "must be an object");
        return false;
    }
    for (const auto& [key, value] : obj.items()) {
        if (!allowed.count(key)) {
            std::string keys;
            for (const auto& k : allowed) keys += (keys.empty() ? "" : ", ") + k;
            error(path + "/" + key, "unknown key (expected one of: " + keys + ")");
        }
    }
    return true;
}

double JsonReader::number(const nlohmann::json& obj, const std::string& path,
                          const std::string& key, std::optional<double> fallback,
                          const std::function<std::string(double)>& check) {
    const std::string p = path + "/" + key;
    if (!obj.is_object() || !obj.contains(key)) {
        if (!fallback) {
            error(p, "missing (a number is required)");
            return 0.0;
        }
        return *fallback;
    }
    const auto& v = obj.at(key);
    if (!v.is_number()) {
        error(p, v, "must be a number");
        return fallback.value_or(0.0);
    }
    const double x = v.get<double>();
    if (!std::isfinite(x)) {
        error(p, v, "must be finite");
        return fallback.value_or(0.0);
    }
    if (check) {
        const std::string why = check(x);
        if (!why.empty()) error(p, v, why);
    }
    return x;
}

std::int64_t JsonReader::integer(const nlohmann::json& obj, const std::string& path,
                                 const std::string& key, std::optional<std::int64_t> fallback,
                                 std::int64_t min_value) {
    const std::string p = path + "/" + key;
    if (!obj.is_object() || !obj.contains(key)) {
        if (!fallback) {
            error(p, "missing (an integer is required)");
            return min_value;
        }
        return *fallback;
    }
    const auto& v = obj.at(key);
    if (!v.is_number_integer()) {
        error(p, v, "must be an integer >= " + std::to_string(min_value));
        return fallback.value_or(min_value);
    }
    const std::int64_t x = v.get<std::int64_t>();
    if (x < min_value) error(p, v, "must be an integer >= " + std::to_string(min_value));
    return x;
}

std::string JsonReader::string(const nlohmann::json& obj, const std::string& path,
                               const std::string& key, std::optional<std::string> fallback,
                               const std::vector<std::string>& choices) {
    const std::string p = path + "/" + key;
    std::string options;
    for (const auto& c : choices) options += (options.empty() ? "" : ", ") + ("\"" + c + "\"");
    if (!obj.is_object() || !obj.contains(key)) {
        if (!fallback) {
            error(p, choices.empty() ? "missing (a string is required)"
                                     : "missing (one of " + options + ")");
            return "";
        }
        return *fallback;
    }
    const auto& v = obj.at(key);
    if (!v.is_string()) {
        error(p, v, choices.empty() ? "must be a string" : "must be one of " + options);
        return fallback.value_or("");
    }
    const std::string s = v.get<std::string>();
    if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end())
        error(p, v, "must be one of " + options);
    return s;
}

bool JsonReader::boolean(const nlohmann::json& obj, const std::string& path, const std::string& key,
                         bool fallback) {
    if (!obj.is_object() || !obj.contains(key)) return fallback;
    const auto& v = obj.at(key);
    if (!v.is_boolean()) {
        error(path + "/" + key, v, "must be true or false");
        return fallback;
    }
    return v.get<bool>();
}

std::function<std::string(double)> positive(const std::string& unit) {
    return [unit](double x) { return x > 0 ? "" : with_unit("must be > 0", unit); };
}
std::function<std::string(double)> non_negative(const std::string& unit) {
    return [unit](double x) { return x >= 0 ? "" : with_unit("must be >= 0", unit); };
}
std::function<std::string(double)> in_range(double lo, double hi, const std::string& unit) {
    return [=](double x) {
        if (x >= lo && x <= hi) return std::string();
        std::ostringstream s;
        s << "must be in [" << lo << ", " << hi << "]";
        return with_unit(s.str(), unit);
    };
}

}  // namespace gouge
