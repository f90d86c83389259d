#include "farm/verify.hpp"

#include "core/errors.hpp"
#include "io/run_file.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace gouge::farm {

namespace fs = std::filesystem;

namespace {

std::string short_id(const std::string& id) {
    return id.substr(0, 12);
}

// Empty when the file is whole; else the reason.
std::string check(const std::string& path, Verified& v) {
    ++v.files;
    if (!fs::exists(path)) return "missing";
    try {
        v.bytes += verify_run_file(path);
        return "";
    } catch (const std::exception& e) {
        const std::string what = e.what();
        // The reader names the file first; keep only the cause.
        return what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what;
    }
}

void move_aside(const fs::path& path) {
    std::error_code ec;
    fs::rename(path, fs::path(path).concat(".corrupt"), ec);
    if (ec) fs::remove(path, ec);
}

// The latest intact checkpoint of a reference at or before `before` (all of them with +inf),
// moving corrupt ones aside on the way; empty if none.
std::string latest_intact_checkpoint(const campaign::Spec& spec, const plan::Layout& layout,
                                     const std::string& reference, double before, Verified& v,
                                     std::ostream& log) {
    const auto cps = plan::reference_checkpoints(spec, layout, reference);
    for (auto it = cps.rbegin(); it != cps.rend(); ++it) {
        if (it->first > before) continue;
        const std::string why = check(it->second.string(), v);
        if (why.empty()) return it->second.string();
        ++v.broken;
        move_aside(it->second);
        log << "[warn] " << it->second.string() << ": " << why << "; moved aside as "
            << it->second.filename().string() << ".corrupt, an earlier checkpoint is used\n";
    }
    return "";
}

// Fork points still to be made whose reference has run past them (done, or with a checkpoint
// after the fork time: such a fork starts while the reference still runs): the checkpoints they
// start from.
void check_fork_sources(const campaign::Spec& spec, const plan::Layout& layout, db::Store& store,
                        Verified& v, std::ostream& log) {
    std::set<std::pair<std::string, int>> made;
    for (const db::ForkPoint& f : store.fork_points())
        made.insert({f.reference_id, f.vibration_index});
    std::map<std::pair<std::string, int>, double> to_make;  // -> fork time
    for (const db::RunRow& r : store.runs())
        if (r.kind == "perturbed" && r.parent && r.vibration_index && r.t_prime &&
            r.state != "done" && !made.count({*r.parent, *r.vibration_index}))
            to_make[{*r.parent, *r.vibration_index}] = spec.vibration.fork_time(*r.t_prime);
    std::set<std::string> references_done;
    for (const db::RunRow& r : store.runs())
        if (r.kind == "reference" && r.state == "done") references_done.insert(r.id);
    for (const auto& [key, fork_time] : to_make) {
        const auto cps = plan::reference_checkpoints(spec, layout, key.first);
        const bool past = !cps.empty() && cps.rbegin()->first > fork_time + 1e-12;
        if (references_done.count(key.first) || past)
            latest_intact_checkpoint(spec, layout, key.first, fork_time + 1e-12, v, log);
    }
}

}  // namespace

Verified verify_finished_stages(const campaign::Spec& spec, const plan::Layout& layout,
                                db::Store& store, std::ostream& log) {
    const auto start = std::chrono::steady_clock::now();
    Verified v;
    const std::vector<db::RunRow> runs = store.runs();
    std::set<std::pair<std::string, int>> fork_needed;  // (reference, index) with runs to go
    for (const db::RunRow& r : runs) {
        if (r.kind == "perturbed" && r.parent && r.vibration_index && r.state != "done")
            fork_needed.insert({*r.parent, *r.vibration_index});
    }

    // Finished runs: their files.
    for (const db::RunRow& r : runs) {
        if (r.state != "done" || r.output.empty()) continue;
        const std::string path = layout.absolute(r.output);
        const std::string why = check(path, v);
        if (why.empty()) continue;
        ++v.broken;
        store.mark_pending(r.id);
        if (r.kind == "perturbed" && r.parent && r.vibration_index)
            fork_needed.insert({*r.parent, *r.vibration_index});
        log << "[warn] " << path << ": " << why << "; the " << r.kind << " run " << short_id(r.id)
            << " at " << r.pressure_mpa << " MPa runs again\n";
    }

    // References still to run: the checkpoint they resume from.
    for (const db::RunRow& r : store.runs()) {
        if (r.kind != "reference" || r.state == "done" || r.checkpoint.empty()) continue;
        const std::string path = layout.absolute(r.checkpoint);
        const std::string why = check(path, v);
        if (why.empty()) continue;
        ++v.broken;
        if (fs::exists(path)) move_aside(path);
        const std::string other = latest_intact_checkpoint(spec, layout, r.id, INFINITY, v, log);
        store.set_checkpoint(r.id, other.empty() ? "" : layout.relative(other));
        log << "[warn] " << path << ": " << why << "; the reference " << short_id(r.id) << " at "
            << r.pressure_mpa << " MPa resumes from "
            << (other.empty() ? std::string("its consolidated state") : other) << "\n";
    }

    // Fork points that runs still need: their checkpoints.
    for (const db::ForkPoint& f : store.fork_points()) {
        if (!fork_needed.count({f.reference_id, f.vibration_index})) continue;
        const std::string path = layout.absolute(f.checkpoint);
        const std::string why = check(path, v);
        if (why.empty()) continue;
        ++v.broken;
        if (fs::exists(path)) move_aside(path);
        store.drop_fork_point(f.reference_id, f.vibration_index);
        log << "[warn] " << path << ": " << why << "; the fork point " << f.vibration_index
            << " of reference " << short_id(f.reference_id) << " is made again\n";
        // Its own source: the reference checkpoints before the fork time.
        latest_intact_checkpoint(spec, layout, f.reference_id, f.fork_time, v, log);
    }

    check_fork_sources(spec, layout, store, v, log);

    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (v.files > 0)
        log << "[info] checked " << v.files << " file(s) of finished stages (" << v.bytes / 1000000
            << " MB, " << static_cast<int>(seconds + 0.5) << " s): "
            << (v.broken == 0 ? std::string("all intact")
                              : std::to_string(v.broken) + " missing or corrupt")
            << "\n";
    return v;
}

}  // namespace gouge::farm
