#pragma once
// Before a campaign starts or resumes: the files its finished stages left behind are read whole
// and checked against their checksums, so that a file deleted or corrupted since is found before
// anything is built on it. Only what is broken runs again (every run is deterministic, so what
// depended on it stays valid):
//   - a finished run whose file is missing or corrupt goes back to pending (a reference resumes
//     from its latest intact checkpoint, whose series reproduce the lost file bit for bit);
//   - a reference checkpoint a pending run would resume from, or a fork would start from, is
//     checked; a corrupt one is moved aside (renamed *.corrupt) and an earlier one is used;
//   - a fork point whose checkpoint is missing or corrupt, while a run still needs it, is dropped
//     and made again.
// Each is reported by one line naming the file, the cause and what runs again.

#include "campaign/spec.hpp"
#include "db/store.hpp"
#include "plan/plan.hpp"

#include <cstdint>
#include <ostream>

namespace gouge::farm {

struct Verified {
    int files = 0;            // checked
    std::uint64_t bytes = 0;  // read
    int broken = 0;           // missing or corrupt
};

Verified verify_finished_stages(const campaign::Spec& spec, const plan::Layout& layout,
                                db::Store& store, std::ostream& log);

}  // namespace gouge::farm
