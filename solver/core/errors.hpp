#pragma once
// Typed errors of the library. Only main() maps them to exit codes:
// ConfigError -> 2 (bad input), IoError and NumericalError -> 1 (run failed).

#include <stdexcept>
#include <string>

namespace gouge {

struct ConfigError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct IoError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct NumericalError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A checkpoint or run file that is corrupt, truncated or from an unknown version: bad input.
struct CorruptFileError : ConfigError {
    using ConfigError::ConfigError;
};

}  // namespace gouge
