#pragma once
// A per-process scratch file for the targets whose reader takes a path.

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <unistd.h>

namespace gouge::fuzz {

inline std::string scratch_file(const std::string& suffix, const std::uint8_t* data,
                                std::size_t size) {
    const std::string path = "/tmp/gouge_fuzz_" + std::to_string(::getpid()) + suffix;
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path;
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace gouge::fuzz
