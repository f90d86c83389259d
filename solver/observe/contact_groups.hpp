#pragma once
// Slipping and sticking contacts per interaction group, as ESyS-Particle counts them: one count per
// pair of particle kinds that touch gouge. A touching pair at its Coulomb cap on the step
// (PairState::slipping) slips; any other touching pair sticks (an unknown state too). The group of
// a pair is its two particles' kinds, which its material row is (neighbor/pair_list.hpp).
//
//   gouge_gouge      gouge with gouge
//   gouge_hcp        gouge with a block's HCP sheet
//   gouge_roughness  gouge with a block's roughness layer
//   gouge_block      gouge with either (the sum of the two above)
// The mixed count of the series (observables.hpp) is gouge_gouge + gouge_block.

#include "contact/force_field.hpp"
#include "neighbor/pair_list.hpp"

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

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

// Touching and slipping pairs per ordered pair of kinds (the material row), over the pairs of
// `pairs` with the state of `ws.pair_state`: integer counts, exact in any order, in one pass. All
// zero when the state does not match the list (no evaluation yet).
struct ContactCounts {
    std::array<std::int64_t, kind_count * kind_count> touching{}, slipping{};
    std::int64_t contacts() const;      // every touching pair
    SlipStickCount with_gouge() const;  // the pairs with a gouge particle
    ContactGroupCounts groups() const;  // per interaction group
};
ContactCounts count_contacts(const PairList& pairs, const ForceWorkspace& ws);
// The same over the pairs whose owner (their lower index) is not a ghost (`ghost` per particle,
// solver/domain/subdomain.hpp): on each rank of a run spread over ranks, so that every pair is
// counted on one rank.
ContactCounts count_contacts(const PairList& pairs, const ForceWorkspace& ws,
                             const std::vector<std::uint8_t>& ghost);
// Adds another's counts (exact).
void add(ContactCounts& to, const ContactCounts& from);

}  // namespace gouge
