#pragma once
// Slipping and sticking contacts per interaction group, as ESyS-Particle counts them: one count per
// pair of particle kinds that touch gouge. A touching pair at its Coulomb cap on the step
// (PairState::slipping) slips; any other touching pair sticks (an unknown state too, as in the
// mixed count of observables.hpp). The group comes from the two particles' kinds.
//
//   gouge_gouge      gouge with gouge
//   gouge_hcp        gouge with a block's HCP sheet
//   gouge_roughness  gouge with a block's roughness layer
//   gouge_block      gouge with either (the sum of the two above)

#include "contact/force_field.hpp"
#include "core/particles.hpp"
#include "neighbor/pair_list.hpp"

#include <array>
#include <cstdint>
#include <string_view>

namespace gouge {

enum class ContactGroup : std::uint8_t { gouge_gouge, gouge_hcp, gouge_roughness, gouge_block };
inline constexpr int contact_group_count = 4;
inline constexpr std::array<std::string_view, contact_group_count> contact_group_names = {
    "gouge_gouge", "gouge_hcp", "gouge_roughness", "gouge_block"};

struct SlipStickCount {
    std::int64_t slipping = 0, sticking = 0;
    double ratio() const;  // slipping / sticking; NaN without a sticking contact
};

using ContactGroupCounts = std::array<SlipStickCount, contact_group_count>;

// Over the pairs of `pairs` with the state of `ws.pair_state`; all zero when the state does not
// match the list (no evaluation yet).
ContactGroupCounts count_contact_groups(const Particles& p, const PairList& pairs,
                                        const ForceWorkspace& ws);

}  // namespace gouge
