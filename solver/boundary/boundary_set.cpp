#include "boundary/boundary_set.hpp"

#include <algorithm>

namespace gouge {

Vec3 BoundarySet::offset(double t) const {
    Vec3 o = Vec3::Zero();
    for (int a = 0; a < 3; ++a) {
        const AxisMotion& m = axis[a];
        if (m.ramp) o[a] += m.ramp->displacement(t);
        if (m.vibration) o[a] += m.vibration->displacement(t);
        if (m.servo) o[a] += m.servo->offset;
    }
    return o;
}

Vec3 BoundarySet::velocity(double t) const {
    Vec3 v = Vec3::Zero();
    for (int a = 0; a < 3; ++a) {
        const AxisMotion& m = axis[a];
        if (m.ramp) v[a] += m.ramp->velocity(t);
        if (m.vibration) v[a] += m.vibration->velocity(t);
        if (m.servo) v[a] += m.servo->speed;
    }
    return v;
}

Vec3 BoundarySet::total_force(const Particles& p) const {
    Vec3 f = Vec3::Zero();
    if (!tethered()) {
        for (Index i : members) f += p.f.col(i);
        return f;
    }
    for (size_t k = 0; k < members.size(); ++k) f += tether_pull(k, p);
    return f;
}

Vec3 BoundarySet::tether_pull(size_t k, const Particles& p) const {
    // The anchor feels the spring's reaction: minus the force on the member (adding it negated
    // is subtracting it, to the bit).
    Vec3 pull;
    for (int c = 0; c < 3; ++c) {
        const double anchor = x0(c, static_cast<Index>(k)) + anchor_offset[c];
        pull[c] = -tether_force(tether, anchor, p.x(c, members[k]));
    }
    return pull;
}

bool BoundarySet::has_servo() const {
    for (const AxisMotion& m : axis)
        if (m.servo) return true;
    return false;
}

Vec3 BoundarySet::mean_position(const Particles& p) const {
    Vec3 s = Vec3::Zero();
    for (Index i : members) s += p.x.col(i);
    return members.empty() ? s : Vec3(s / static_cast<double>(members.size()));
}

std::vector<std::int32_t> rigid_bodies(const std::vector<BoundarySet>& sets, Index particle_count) {
    std::vector<std::int32_t> body;
    for (size_t s = 0; s < sets.size(); ++s) {
        if (sets[s].internal_forces) continue;
        if (body.empty()) body.assign(static_cast<size_t>(particle_count), 0);
        for (Index i : sets[s].members)
            body[static_cast<size_t>(i)] = static_cast<std::int32_t>(s + 1);
    }
    return body;
}

void attach(BoundarySet& set, Particles& p) {
    std::sort(set.members.begin(), set.members.end());
    set.x0.resize(3, static_cast<Index>(set.members.size()));
    for (size_t k = 0; k < set.members.size(); ++k) {
        const Index i = set.members[k];
        set.x0.col(static_cast<Index>(k)) = p.x.col(i);
        p.inv_mass[i] = set.tethered() ? 1.0 / p.mass[i] : 0.0;
        p.inv_inertia[i] = 0.0;
    }
}

void rebase(BoundarySet& set, const Particles& p, double t) {
    if (set.tethered()) {  // the anchors where the next step would place them
        place_anchors(set, p, t);
        set.x0.colwise() += set.anchor_offset;
    } else {
        for (size_t k = 0; k < set.members.size(); ++k)
            set.x0.col(static_cast<Index>(k)) = p.x.col(set.members[k]);
    }
    for (AxisMotion& m : set.axis) m = AxisMotion{};
    set.anchor_offset.setZero();
}

void place(const BoundarySet& set, Particles& p, double t) {
    if (set.tethered()) return;
    const Vec3 o = set.offset(t);
    const Vec3 v = set.velocity(t);
    for (size_t k = 0; k < set.members.size(); ++k) {
        const Index i = set.members[k];
        p.x.col(i) = set.x0.col(static_cast<Index>(k)) + o;
        p.v.col(i) = v;
        p.w.col(i).setZero();
    }
}

void update_servos(BoundarySet& set, const Particles& p, double dt) {
    if (!set.has_servo() || set.tethered()) return;
    update_servos(set, set.total_force(p), dt);
}

void update_servos(BoundarySet& set, const Vec3& f, double dt) {
    if (set.tethered()) return;
    for (int a = 0; a < 3; ++a) {
        if (!set.axis[a].servo) continue;
        Servo& s = *set.axis[a].servo;
        const double error = s.load + s.push * f[a];
        s.speed = std::clamp(s.push * s.gain * error, -s.max_speed, s.max_speed);
        s.offset += s.speed * dt;
    }
}

Vec3 member_displacement(const BoundarySet& set, const Particles& p) {
    Vec3 moved = Vec3::Zero();
    for (size_t k = 0; k < set.members.size(); ++k)
        moved += p.x.col(set.members[k]) - set.x0.col(static_cast<Index>(k));
    return moved;
}

void place_anchors(BoundarySet& set, const Particles& p, double t) {
    place_anchors(set, set.has_servo() ? member_displacement(set, p) : Vec3::Zero(),
                  static_cast<Index>(set.members.size()), t);
}

void place_anchors(BoundarySet& set, const Vec3& displacement, Index n, double t) {
    for (int a = 0; a < 3; ++a) {
        AxisMotion& m = set.axis[a];
        if (!m.servo || n == 0) continue;
        // The springs pull the members with k (x0 + o - x) each: they carry push * load in
        // total when o is the members' mean displacement plus push * load / (n k).
        const double moved = displacement[a];
        const double balanced =
            moved / static_cast<double>(n) +
            m.servo->push * m.servo->load / (static_cast<double>(n) * set.tether);
        double prescribed = 0.0;
        if (m.ramp) prescribed += m.ramp->displacement(t);
        if (m.vibration) prescribed += m.vibration->displacement(t);
        m.servo->offset = balanced - prescribed;
        m.servo->speed = 0.0;  // placed, not driven
    }
    set.anchor_offset = set.offset(t);
}

void anchor(BoundarySet& set, const Particles& p, double t, std::vector<Tether>& out) {
    place_anchors(set, p, t);
    append_tethers(set, out);
}

void append_tethers(const BoundarySet& set, std::vector<Tether>& out) {
    const Index n = static_cast<Index>(set.members.size());
    for (Index k = 0; k < n; ++k)
        out.push_back(Tether{set.members[static_cast<size_t>(k)], set.tether,
                             set.x0.col(k) + set.anchor_offset});
}

}  // namespace gouge
