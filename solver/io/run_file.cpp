#include "io/run_file.hpp"

#include "core/errors.hpp"
#include "io/hdf5.hpp"
#include "io/xdmf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fcntl.h>
#include <limits>
#include <mutex>
#include <unistd.h>
#include <unordered_map>

#ifndef GOUGE_VERSION
#define GOUGE_VERSION "unknown"
#endif
#ifndef GOUGE_GIT_HASH
#define GOUGE_GIT_HASH "unknown"
#endif

namespace gouge {

using nlohmann::json;

std::string canonical_hash(const json& doc) {
    const std::string s = doc.dump();  // nlohmann's object keys are sorted: canonical
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) {
        h ^= c;
        h *= 1099511628211ull;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

Provenance current_provenance(const json& scene, std::string run_id) {
    return {GOUGE_VERSION, GOUGE_GIT_HASH, canonical_hash(scene), std::move(run_id)};
}

namespace {

// Motion of one axis as 18 doubles: ramp (flag, v0, t_start, ramp_time), vibration (flag, A, f0,
// tau, duration, t_prime), servo (flag, load, push, gain, max_speed, offset, speed), the ramp's
// initial speed (from version 4; files before have the first 17).
constexpr size_t motion_width = 18, motion_width_before_4 = 17;

void pack_motion(const AxisMotion& m, double* o) {
    o[0] = m.ramp ? 1 : 0;
    if (m.ramp) {
        o[1] = m.ramp->v0, o[2] = m.ramp->t_start, o[3] = m.ramp->ramp_time;
        o[17] = m.ramp->v_initial;
    }
    o[4] = m.vibration ? 1 : 0;
    if (m.vibration) {
        o[5] = m.vibration->amplitude, o[6] = m.vibration->frequency, o[7] = m.vibration->tau;
        o[8] = m.vibration->duration, o[9] = m.vibration->t_prime;
    }
    o[10] = m.servo ? 1 : 0;
    if (m.servo) {
        o[11] = m.servo->load, o[12] = m.servo->push, o[13] = m.servo->gain;
        o[14] = m.servo->max_speed, o[15] = m.servo->offset, o[16] = m.servo->speed;
    }
}

AxisMotion unpack_motion(const double* o, size_t width) {
    AxisMotion m;
    if (o[0] != 0)
        m.ramp = VelocityRamp{o[1], o[2], o[3], width > motion_width_before_4 ? o[17] : 0.0};
    if (o[4] != 0) m.vibration = Vibration{o[5], o[6], o[7], o[8], o[9]};
    if (o[10] != 0) m.servo = Servo{o[11], o[12], o[13], o[14], o[15], o[16]};
    return m;
}

void scalar(const h5::File& f, const std::string& path, double v) {
    h5::write(f, path, &v, 1);
}
double scalar(const h5::File& f, const std::string& path) {
    const auto v = h5::read_double(f, path);
    if (v.size() != 1) throw CorruptFileError(f.path() + ": " + path + " must hold one value");
    return v[0];
}

void fsync_path(const std::string& path) {
    errno = 0;
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw IoError(path + ": cannot reopen to sync" + os_cause());
    const int rc = ::fsync(fd);
    const std::string cause = os_cause();
    ::close(fd);
    if (rc != 0) throw IoError(path + ": fsync failed" + cause);
}

void write_header(const h5::File& f, const Simulation& sim, const json& scene,
                  const Provenance& prov) {
    h5::attr(f, "/", "format", std::string("gouge-run"));
    h5::attr(f, "/", "format_version", run_file_format_version);
    h5::attr(f, "/", "gouge_version", prov.gouge_version);
    h5::attr(f, "/", "git_hash", prov.git_hash);
    h5::attr(f, "/", "scene_hash", prov.scene_hash);
    h5::attr(f, "/", "run_id", prov.run_id);
    h5::attr(f, "/", "time", sim.time());
    h5::attr(f, "/", "step", static_cast<std::int64_t>(sim.step));
    h5::attr(f, "/", "particles", static_cast<std::int64_t>(sim.p.size()));
    h5::attr(f, "/", "created", static_cast<std::int64_t>(std::time(nullptr)));
    h5::write_string(f, "/scene", scene.dump(1));
}

void write_run_control(const h5::File& f, const Simulation& sim) {
    h5::make_group(f, "/run");
    scalar(f, "/run/step", static_cast<double>(sim.step));
    scalar(f, "/run/dt", sim.dt);
    scalar(f, "/run/integrator", sim.integrator == Integrator::velocity_verlet ? 1 : 0);
    scalar(f, "/run/sample_every", static_cast<double>(sim.sample_every));
    scalar(f, "/run/skin", sim.skin);
    scalar(f, "/run/forces_current", sim.forces_current ? 1 : 0);
    scalar(f, "/run/periodic_x", sim.box.periodic_x ? 1 : 0);
    scalar(f, "/run/lx", sim.box.lx);
    scalar(f, "/run/stress_set", sim.observe.stress_set);
    scalar(f, "/run/bottom_set", sim.observe.bottom_set);
    scalar(f, "/run/area", sim.observe.area);
    std::vector<double> windows;
    for (const auto& [a, b] : sim.dense_windows) windows.push_back(a), windows.push_back(b);
    h5::write(f, "/run/dense_windows", windows.data(), sim.dense_windows.size(), 2);
}

void write_state(const h5::File& f, const Particles& p) {
    const size_t n = static_cast<size_t>(p.size());
    h5::make_group(f, "/state");
    h5::write(f, "/state/id", p.id.data(), n);
    std::vector<std::int32_t> groups(n);
    for (size_t i = 0; i < n; ++i) groups[i] = group_code(p.group[i]);
    h5::write(f, "/state/group", groups.data(), n);
    h5::write(f, "/state/radius", p.radius.data(), n);
    h5::write(f, "/state/mass", p.mass.data(), n);
    h5::write(f, "/state/inv_mass", p.inv_mass.data(), n);
    h5::write(f, "/state/inv_inertia", p.inv_inertia.data(), n);
    h5::write(f, "/state/position", p.x.data(), n, 3);
    h5::write(f, "/state/velocity", p.v.data(), n, 3);
    h5::write(f, "/state/angular_velocity", p.w.data(), n, 3);
    h5::write(f, "/state/force", p.f.data(), n, 3);
    h5::write(f, "/state/torque", p.torque.data(), n, 3);
}

void write_forcefield(const h5::File& f, const ForceField& ff) {
    h5::make_group(f, "/forcefield");
    std::vector<double> mat;
    json names = json::array();
    for (size_t k = 0; k < ff.material.size(); ++k) {
        const auto& m = ff.material[k];
        mat.insert(mat.end(), {m.kn, m.ks, m.mu_static, m.mu_dynamic});
        names.push_back(ff.law_name[k]);
    }
    h5::write(f, "/forcefield/materials", mat.data(), ff.material.size(), 4);
    std::vector<double> restitution;
    for (const auto& m : ff.material) restitution.push_back(m.restitution);
    h5::write(f, "/forcefield/restitution", restitution.data(), restitution.size());
    h5::write_string(f, "/forcefield/law_names", names.dump());
    std::vector<double> walls;
    for (const auto& w : ff.walls)
        walls.insert(walls.end(), {double(w.axis), w.position, w.side, w.k});
    h5::write(f, "/forcefield/walls", walls.data(), ff.walls.size(), 4);
    scalar(f, "/forcefield/scaling", ff.scaling == StiffnessScaling::radius ? 1 : 0);
    scalar(f, "/forcefield/damping", ff.damping);
    scalar(f, "/forcefield/local_damping", ff.local_damping);
}

void write_bonds(const h5::File& f, const Bonds& b, const Particles& p) {
    h5::make_group(f, "/bonds");
    std::vector<Id> bi(b.size()), bj(b.size());
    for (Index k = 0; k < b.size(); ++k) bi[k] = p.id[b.i[k]], bj[k] = p.id[b.j[k]];
    h5::write(f, "/bonds/i", bi.data(), bi.size());
    h5::write(f, "/bonds/j", bj.data(), bj.size());
    h5::write(f, "/bonds/r0", b.r0.data(), b.r0.size());
    h5::write(f, "/bonds/shift_x", b.shift_x.data(), b.shift_x.size());
    scalar(f, "/bonds/kr", b.law.kr);
}

// The pair list's last build positions, and the contact history of the pairs that have one,
// keyed by the particle ids.
void write_pairs(const h5::File& f, const PairList& pl, const Particles& p) {
    h5::make_group(f, "/pairs");
    h5::write(f, "/pairs/x_at_build", pl.x_at_build.data(),
              static_cast<size_t>(pl.x_at_build.cols()), 3);
    std::vector<Id> owner, partner;
    std::vector<double> spring;
    std::vector<std::uint8_t> sliding;
    for (Index i = 0; i < p.size(); ++i) {
        for (Index k = pl.owner_begin(i); k < pl.owner_end(i); ++k) {
            const ShearHistory& h = pl.history[k];
            if (h.spring.isZero(0.0) && !h.sliding) continue;
            owner.push_back(p.id[i]);
            partner.push_back(p.id[pl.partner[k]]);
            spring.insert(spring.end(), {h.spring[0], h.spring[1], h.spring[2]});
            sliding.push_back(h.sliding ? 1 : 0);
        }
    }
    h5::write(f, "/pairs/owner", owner.data(), owner.size());
    h5::write(f, "/pairs/partner", partner.data(), partner.size());
    h5::write(f, "/pairs/shear_spring", spring.data(), sliding.size(), 3);
    h5::write(f, "/pairs/sliding", sliding.data(), sliding.size());
    scalar(f, "/pairs/builds", static_cast<double>(pl.builds));
}

void write_boundary_sets(const h5::File& f, const std::vector<BoundarySet>& sets,
                         const Particles& p) {
    h5::make_group(f, "/boundary");
    json set_names = json::array();
    for (size_t s = 0; s < sets.size(); ++s) {
        const BoundarySet& bs = sets[s];
        set_names.push_back(bs.name);
        const std::string g = "/boundary/" + std::to_string(s);
        h5::make_group(f, g);
        h5::attr(f, g, "name", bs.name);
        h5::attr(f, g, "internal_forces", static_cast<std::int64_t>(bs.internal_forces));
        if (bs.tethered()) h5::attr(f, g, "tether", bs.tether);
        std::vector<Id> ids;
        for (Index i : bs.members) ids.push_back(p.id[i]);
        h5::write(f, g + "/members", ids.data(), ids.size());
        h5::write(f, g + "/x0", bs.x0.data(), ids.size(), 3);
        double motion[3 * motion_width] = {};
        for (int a = 0; a < 3; ++a) pack_motion(bs.axis[a], motion + a * motion_width);
        h5::write(f, g + "/motion", motion, 3, motion_width);
    }
    h5::write_string(f, "/boundary/names", set_names.dump());
}

void write_series(const h5::File& f, const Series& series) {
    h5::make_group(f, "/series");
    for (size_t c = 0; c < series.names.size(); ++c)
        h5::write(f, "/series/" + series.names[c], series.columns[c].data(),
                  series.columns[c].size());
}

}  // namespace

// The serial HDF5 library is not thread-safe: one file operation at a time in this process.
std::mutex& hdf5_mutex() {
    static std::mutex m;
    return m;
}

void write_run_file(const std::string& path, const Simulation& sim, const json& scene,
                    const Provenance& prov) {
    const std::lock_guard<std::mutex> lock(hdf5_mutex());
    const std::string tmp = path + ".tmp";
    try {
        h5::File f = h5::File::create(tmp);
        write_header(f, sim, scene, prov);
        write_run_control(f, sim);
        write_state(f, sim.p);
        write_forcefield(f, sim.ff);
        write_bonds(f, sim.bonds, sim.p);
        write_pairs(f, sim.pairs, sim.p);
        write_boundary_sets(f, sim.sets, sim.p);
        write_series(f, sim.series);
        h5::attr(f, "/", "complete", static_cast<std::int64_t>(1));
        f.flush();
        f.close();
        fsync_path(tmp);
    } catch (...) {
        std::remove(tmp.c_str());  // a half-written file keeps no name
        throw;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
        throw IoError(path + ": cannot rename " + tmp + " into place" + os_cause());
    write_xdmf_sidecar(path, static_cast<long>(sim.p.size()), sim.time());
}

namespace {
// The file's format version, once it is known to be one this gouge reads, whole.
std::int64_t check_header(const h5::File& f, const std::string& path) {
    if (!h5::has_attr(f, "/", "format") || h5::attr_string(f, "/", "format") != "gouge-run")
        throw CorruptFileError(path + ": not a gouge run file or checkpoint (no format tag)");
    const std::int64_t version = h5::attr_int64(f, "/", "format_version");
    if (version < oldest_readable_run_file_version || version > run_file_format_version)
        throw CorruptFileError(
            path + ": file format version " + std::to_string(version) +
            " is not supported (this gouge reads versions " +
            std::to_string(oldest_readable_run_file_version) + " to " +
            std::to_string(run_file_format_version) +
            (version > run_file_format_version ? "; written by a newer gouge)" : ")"));
    if (!h5::has_attr(f, "/", "complete"))
        throw CorruptFileError(path + ": the file was not completely written");
    return version;
}

// The version that added each series column after the first; a file of an older version reads it
// as NaN over its samples (docs/reference/run-file.md, the version table).
std::int64_t series_column_version(const std::string& name) {
    if (name == "kinetic_energy_bulk") return 3;
    for (const char* added :
         {"substrate_shear_stress", "substrate_normal_stress", "gouge_thickness",
          "slip_stick_ratio_gouge_gouge", "slip_stick_ratio_gouge_hcp",
          "slip_stick_ratio_gouge_roughness", "slip_stick_ratio_gouge_block"})
        if (name == added) return 5;
    return 1;
}

// The series of a file of `version`: a column the version did not have yet is NaN over its
// samples.
void read_series_columns(const h5::File& f, std::int64_t version, const std::string& path,
                         Series& s) {
    size_t rows = 0;
    for (size_t c = 0; c < s.names.size(); ++c) {
        if (version < series_column_version(s.names[c])) continue;
        s.columns[c] = h5::read_double(f, "/series/" + s.names[c]);
        rows = s.columns[c].size();
    }
    for (size_t c = 0; c < s.names.size(); ++c)
        if (version < series_column_version(s.names[c]))
            s.columns[c].assign(rows, std::numeric_limits<double>::quiet_NaN());
    for (const auto& col : s.columns)
        if (col.size() != s.rows())
            throw CorruptFileError(path + ": /series columns differ in length");
}
}  // namespace

std::uint64_t verify_run_file(const std::string& path) {
    const std::lock_guard<std::mutex> lock(hdf5_mutex());
    h5::File f = h5::File::open_read(path);
    check_header(f, path);
    return h5::verify_checksums(f);
}

Series read_series(const std::string& path, double* time) {
    const std::lock_guard<std::mutex> lock(hdf5_mutex());
    h5::File f = h5::File::open_read(path);
    const std::int64_t version = check_header(f, path);
    Series s(observable_names());
    read_series_columns(f, version, path, s);
    if (time) *time = h5::attr_double(f, "/", "time");
    return s;
}

namespace {

void need(const std::string& path, size_t got, size_t want, const std::string& what) {
    if (got != want)
        throw CorruptFileError(path + ": " + what + " has " + std::to_string(got) +
                               " values, expected " + std::to_string(want));
}

void read_vector(const h5::File& f, const std::string& path, const std::string& name, Index n,
                 VecX& dst) {
    const auto v = h5::read_double(f, name);
    need(path, v.size(), static_cast<size_t>(n), name);
    dst = Eigen::Map<const VecX>(v.data(), n);
}

void read_matrix(const h5::File& f, const std::string& path, const std::string& name, Index cols,
                 Mat3X& dst) {
    const auto v = h5::read_double(f, name);
    need(path, v.size(), 3 * static_cast<size_t>(cols), name);
    dst = Eigen::Map<const Mat3X>(v.data(), 3, cols);
}

// The array index of each particle id of /state.
class ParticleIndex {
public:
    explicit ParticleIndex(std::string path) : path_(std::move(path)) {}
    void add(Id id, Index i) { index_of_[id] = i; }
    Index operator()(Id id) const {
        const auto it = index_of_.find(id);
        if (it == index_of_.end())
            throw CorruptFileError(path_ + ": refers to particle id " + std::to_string(id) +
                                   " which is not in /state");
        return it->second;
    }

private:
    std::string path_;
    std::unordered_map<Id, Index> index_of_;
};

void read_provenance(const h5::File& f, const std::string& path, RestoredRun& out) {
    out.provenance = {h5::attr_string(f, "/", "gouge_version"), h5::attr_string(f, "/", "git_hash"),
                      h5::attr_string(f, "/", "scene_hash"), h5::attr_string(f, "/", "run_id")};
    try {
        out.scene = json::parse(h5::read_string(f, "/scene"));
    } catch (const json::exception&) {
        throw CorruptFileError(path + ": /scene is not valid JSON");
    }
}

void read_run_control(const h5::File& f, Simulation& sim) {
    sim.step = static_cast<std::int64_t>(scalar(f, "/run/step"));
    sim.dt = scalar(f, "/run/dt");
    sim.integrator = scalar(f, "/run/integrator") != 0 ? Integrator::velocity_verlet
                                                       : Integrator::symplectic_euler;
    sim.sample_every = static_cast<std::int64_t>(scalar(f, "/run/sample_every"));
    sim.skin = scalar(f, "/run/skin");
    sim.forces_current = scalar(f, "/run/forces_current") != 0;
    sim.box.periodic_x = scalar(f, "/run/periodic_x") != 0;
    sim.box.lx = scalar(f, "/run/lx");
    sim.observe.stress_set = static_cast<int>(scalar(f, "/run/stress_set"));
    sim.observe.bottom_set = static_cast<int>(scalar(f, "/run/bottom_set"));
    sim.observe.area = scalar(f, "/run/area");
    const auto windows = h5::read_double(f, "/run/dense_windows");
    for (size_t k = 0; k + 1 < windows.size(); k += 2)
        sim.dense_windows.emplace_back(windows[k], windows[k + 1]);
}

void read_state(const h5::File& f, const std::string& path, Particles& p, ParticleIndex& index) {
    const auto ids = h5::read_int64(f, "/state/id");
    const Index n = static_cast<Index>(ids.size());
    p.resize(n);
    p.id = ids;
    const auto groups = h5::read_int32(f, "/state/group");
    need(path, groups.size(), static_cast<size_t>(n), "/state/group");
    for (Index i = 0; i < n; ++i) {
        const auto g = group_from_code(groups[i]);
        if (!g) throw CorruptFileError(path + ": /state/group holds an unknown group code");
        p.group[i] = *g;
        index.add(p.id[i], i);
    }
    read_vector(f, path, "/state/radius", n, p.radius);
    read_vector(f, path, "/state/mass", n, p.mass);
    read_vector(f, path, "/state/inv_mass", n, p.inv_mass);
    read_vector(f, path, "/state/inv_inertia", n, p.inv_inertia);
    read_matrix(f, path, "/state/position", n, p.x);
    read_matrix(f, path, "/state/velocity", n, p.v);
    read_matrix(f, path, "/state/angular_velocity", n, p.w);
    read_matrix(f, path, "/state/force", n, p.f);
    read_matrix(f, path, "/state/torque", n, p.torque);
}

void read_forcefield(const h5::File& f, std::int64_t version, const std::string& path,
                     ForceField& ff) {
    const auto materials = h5::read_double(f, "/forcefield/materials");
    need(path, materials.size(), 4 * ff.material.size(), "/forcefield/materials");
    const json names = json::parse(h5::read_string(f, "/forcefield/law_names"), nullptr, false);
    for (size_t k = 0; k < ff.material.size(); ++k) {
        ff.material[k] = {materials[4 * k], materials[4 * k + 1], materials[4 * k + 2],
                          materials[4 * k + 3]};
        if (names.is_array() && k < names.size() && names[k].is_string())
            ff.law_name[k] = names[k].get<std::string>();
    }
    if (version >= 2) {  // version 1 had no dashpots
        const auto restitution = h5::read_double(f, "/forcefield/restitution");
        need(path, restitution.size(), ff.material.size(), "/forcefield/restitution");
        for (size_t k = 0; k < ff.material.size(); ++k) ff.material[k].restitution = restitution[k];
    }
    const auto walls = h5::read_double(f, "/forcefield/walls");
    for (size_t k = 0; k + 3 < walls.size(); k += 4)
        ff.walls.push_back(
            {static_cast<std::uint8_t>(walls[k]), walls[k + 1], walls[k + 2], walls[k + 3]});
    ff.scaling =
        scalar(f, "/forcefield/scaling") != 0 ? StiffnessScaling::radius : StiffnessScaling::none;
    ff.damping = scalar(f, "/forcefield/damping");
    // Version 2 added local damping; a version-1 file had none.
    ff.local_damping = version >= 2 ? scalar(f, "/forcefield/local_damping") : 0.0;
}

void read_bonds(const h5::File& f, const std::string& path, const ParticleIndex& index, Index n,
                Bonds& bonds) {
    const auto bi = h5::read_int64(f, "/bonds/i"), bj = h5::read_int64(f, "/bonds/j");
    const auto r0 = h5::read_double(f, "/bonds/r0"), shift = h5::read_double(f, "/bonds/shift_x");
    need(path, bj.size(), bi.size(), "/bonds/j");
    need(path, r0.size(), bi.size(), "/bonds/r0");
    need(path, shift.size(), bi.size(), "/bonds/shift_x");
    bonds.law.kr = scalar(f, "/bonds/kr");
    for (size_t k = 0; k < bi.size(); ++k) bonds.add(index(bi[k]), index(bj[k]), r0[k], shift[k]);
    bonds.index(n);
}

BoundarySet read_boundary_set(const h5::File& f, const std::string& path, const std::string& g,
                              const ParticleIndex& index) {
    BoundarySet bs;
    // (absent from files written before sets could leave their internal forces out)
    bs.internal_forces =
        !h5::has_attr(f, g, "internal_forces") || h5::attr_int64(f, g, "internal_forces") != 0;
    bs.tether = h5::has_attr(f, g, "tether") ? h5::attr_double(f, g, "tether") : 0.0;
    if (!(bs.tether >= 0.0) || !std::isfinite(bs.tether))
        throw CorruptFileError(path + ": " + g + ": tether stiffness " + std::to_string(bs.tether) +
                               " is not a finite number >= 0");
    for (Id id : h5::read_int64(f, g + "/members")) bs.members.push_back(index(id));
    read_matrix(f, path, g + "/x0", static_cast<Index>(bs.members.size()), bs.x0);
    const auto motion = h5::read_double(f, g + "/motion");
    const size_t width =
        motion.size() == 3 * motion_width_before_4 ? motion_width_before_4 : motion_width;
    need(path, motion.size(), 3 * width, g + "/motion");
    for (int a = 0; a < 3; ++a) bs.axis[a] = unpack_motion(motion.data() + a * width, width);
    return bs;
}

void read_boundary_sets(const h5::File& f, const std::string& path, const ParticleIndex& index,
                        std::vector<BoundarySet>& sets) {
    const json set_names = json::parse(h5::read_string(f, "/boundary/names"), nullptr, false);
    if (!set_names.is_array()) throw CorruptFileError(path + ": /boundary/names is not a list");
    for (size_t s = 0; s < set_names.size(); ++s) {
        const std::string name = set_names[s].get<std::string>();
        BoundarySet bs = read_boundary_set(f, path, "/boundary/" + std::to_string(s), index);
        bs.name = name;
        sets.push_back(std::move(bs));
    }
}

// The pair list as stored: the positions of its last build and the contact history.
struct StoredPairs {
    Mat3X x_at_build;
    std::vector<std::int64_t> owner, partner;
    std::vector<double> spring;
    std::vector<std::uint8_t> sliding;
    double builds = 0;
};

StoredPairs read_pairs(const h5::File& f, const std::string& path, Index n) {
    StoredPairs s;
    read_matrix(f, path, "/pairs/x_at_build", n, s.x_at_build);
    s.owner = h5::read_int64(f, "/pairs/owner");
    s.partner = h5::read_int64(f, "/pairs/partner");
    s.spring = h5::read_double(f, "/pairs/shear_spring");
    s.sliding = h5::read_uint8(f, "/pairs/sliding");
    need(path, s.partner.size(), s.owner.size(), "/pairs/partner");
    need(path, s.spring.size(), 3 * s.owner.size(), "/pairs/shear_spring");
    need(path, s.sliding.size(), s.owner.size(), "/pairs/sliding");
    s.builds = scalar(f, "/pairs/builds");
    return s;
}

// The pair list rebuilt from the positions of its last build, then its history restored.
void restore_pairs(const StoredPairs& s, const std::string& path, const ParticleIndex& index,
                   Simulation& sim) {
    sim.prepare(&s.x_at_build);
    sim.pairs.builds = static_cast<std::int64_t>(s.builds);
    for (size_t k = 0; k < s.owner.size(); ++k) {
        const Index i = index(s.owner[k]), j = index(s.partner[k]);
        const auto b = sim.pairs.partner.begin() + sim.pairs.owner_begin(i);
        const auto e = sim.pairs.partner.begin() + sim.pairs.owner_end(i);
        const auto it = std::lower_bound(b, e, j);
        if (it == e || *it != j)
            throw CorruptFileError(
                path + ": contact history for pair (" + std::to_string(s.owner[k]) + ", " +
                std::to_string(s.partner[k]) + ") has no pair in the restored list");
        ShearHistory& h = sim.pairs.history[it - sim.pairs.partner.begin()];
        h.spring = Vec3(s.spring[3 * k], s.spring[3 * k + 1], s.spring[3 * k + 2]);
        h.sliding = s.sliding[k] != 0;
    }
}

}  // namespace

RestoredRun read_run_file(const std::string& path) {
    std::unique_lock<std::mutex> lock(hdf5_mutex());
    h5::File f = h5::File::open_read(path);
    const std::int64_t version = check_header(f, path);

    RestoredRun out;
    out.format_version = version;
    read_provenance(f, path, out);
    Simulation& sim = out.sim;
    read_run_control(f, sim);
    ParticleIndex index(path);
    read_state(f, path, sim.p, index);
    read_forcefield(f, version, path, sim.ff);
    read_bonds(f, path, index, sim.p.size(), sim.bonds);
    read_boundary_sets(f, path, index, sim.sets);
    read_series_columns(f, version, path, sim.series);
    const StoredPairs pairs = read_pairs(f, path, sim.p.size());
    f.close();
    lock.unlock();  // the rest touches no file
    restore_pairs(pairs, path, index, sim);
    return out;
}

}  // namespace gouge
