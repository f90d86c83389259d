#pragma once
// The database of a campaign folder, or a ConfigError that says how to make one: the one check
// every `campaign` subcommand that reads a finished or running study makes first.

#include "core/errors.hpp"

#include <filesystem>
#include <string>

namespace gouge {

inline std::string db_of(const std::string& dir) {
    const std::string path = dir + "/campaign.db";
    if (!std::filesystem::exists(path))
        throw ConfigError(dir +
                          ": not a campaign folder (no campaign.db); run `campaign run FILE "
                          "--workdir " +
                          dir + "` first");
    return path;
}

}  // namespace gouge
