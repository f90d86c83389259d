#pragma once
// Typed reading of a JSON document with every problem reported together, each as
//   file: /json/pointer = value: must be ... (unit)
// Unknown keys are errors. After reading, call finish() to throw one ConfigError listing all.

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace gouge {

class JsonReader {
public:
    explicit JsonReader(std::string file) : file_(std::move(file)) {}

    // Parses text; a syntax error is recorded and returns null.
    nlohmann::json parse(const std::string& text);

    void error(const std::string& path, const nlohmann::json& value, const std::string& expected);
    void error(const std::string& path, const std::string& message);  // "file: path: message"
    bool ok() const { return errors_.empty(); }
    const std::vector<std::string>& errors() const { return errors_; }
    void finish() const;  // throws ConfigError with all errors, one per line

    // Records an error for every key of `obj` not in `allowed`. False if obj is not an object.
    bool object(const nlohmann::json& obj, const std::string& path,
                const std::set<std::string>& allowed);

    // A number at obj[key]; `required` false returns fallback when absent. `check` returns an
    // empty string when the value is fine, else what is expected.
    double number(const nlohmann::json& obj, const std::string& path, const std::string& key,
                  std::optional<double> fallback,
                  const std::function<std::string(double)>& check = nullptr);
    std::int64_t integer(const nlohmann::json& obj, const std::string& path, const std::string& key,
                         std::optional<std::int64_t> fallback, std::int64_t min_value);
    std::string string(const nlohmann::json& obj, const std::string& path, const std::string& key,
                       std::optional<std::string> fallback,
                       const std::vector<std::string>& choices = {});
    bool boolean(const nlohmann::json& obj, const std::string& path, const std::string& key,
                 bool fallback);

    const std::string& file() const { return file_; }

private:
    std::string file_;
    std::vector<std::string> errors_;
};

// Checks for JsonReader::number.
std::function<std::string(double)> positive(const std::string& unit = "");
std::function<std::string(double)> non_negative(const std::string& unit = "");
std::function<std::string(double)> in_range(double lo, double hi, const std::string& unit = "");

}  // namespace gouge
