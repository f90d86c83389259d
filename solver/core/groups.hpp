#pragma once
// Particle groups: what a particle is made of (kind) and which body it belongs to (block).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace gouge {

enum class Kind : std::uint8_t { gouge = 0, hcp = 1, roughness = 2 };
enum class Block : std::uint8_t { none = 0, substrate = 1, driver = 2 };
inline constexpr int kind_count = 3;

// A group is a (kind, block) pair, written "gouge", "substrate_hcp", "driver_roughness", ...
// Group codes in particle files: 0 gouge, 1 substrate_hcp, 2 substrate_roughness,
// 3 driver_hcp, 4 driver_roughness.
struct Group {
    Kind kind = Kind::gouge;
    Block block = Block::none;
    friend bool operator==(const Group&, const Group&) = default;
};

inline constexpr std::array<std::string_view, 5> group_names = {
    "gouge", "substrate_hcp", "substrate_roughness", "driver_hcp", "driver_roughness"};

inline int group_code(Group g) {
    if (g.kind == Kind::gouge) return 0;
    const int base = g.block == Block::substrate ? 1 : 3;
    return base + (g.kind == Kind::roughness ? 1 : 0);
}

inline std::optional<Group> group_from_code(int code) {
    switch (code) {
    case 0:
        return Group{Kind::gouge, Block::none};
    case 1:
        return Group{Kind::hcp, Block::substrate};
    case 2:
        return Group{Kind::roughness, Block::substrate};
    case 3:
        return Group{Kind::hcp, Block::driver};
    case 4:
        return Group{Kind::roughness, Block::driver};
    default:
        return std::nullopt;
    }
}

inline std::optional<Group> group_from_name(std::string_view name) {
    for (int c = 0; c < static_cast<int>(group_names.size()); ++c)
        if (group_names[c] == name) return group_from_code(c);
    return std::nullopt;
}

inline std::string group_name(Group g) {
    return std::string(group_names[group_code(g)]);
}

inline std::optional<Kind> kind_from_name(std::string_view name) {
    if (name == "gouge") return Kind::gouge;
    if (name == "hcp") return Kind::hcp;
    if (name == "roughness") return Kind::roughness;
    return std::nullopt;
}

inline const char* kind_name(Kind k) {
    switch (k) {
    case Kind::gouge:
        return "gouge";
    case Kind::hcp:
        return "hcp";
    case Kind::roughness:
        return "roughness";
    }
    return "?";
}

}  // namespace gouge
