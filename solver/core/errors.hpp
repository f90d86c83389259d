#pragma once
// Typed errors of the library. Only main() maps them to exit codes:
// ConfigError -> 2 (bad input), IoError and NumericalError -> 1 (run failed).

#include <cerrno>
#include <cstring>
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

// The system's reason for the last failed call, as " (reason)", or "" when errno is 0: set errno
// to 0 before a call whose failure is reported with it, so that no stale reason is named.
inline std::string os_cause() {
    return errno != 0 ? std::string(" (") + std::strerror(errno) + ")" : std::string();
}

// A checkpoint or run file that is corrupt, truncated or from an unknown version: bad input.
struct CorruptFileError : ConfigError {
    using ConfigError::ConfigError;
};

}  // namespace gouge
