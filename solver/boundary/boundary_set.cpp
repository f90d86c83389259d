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
    for (Index i : members) f += p.f.col(i);
    return f;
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
        p.inv_mass[i] = 0.0;
        p.inv_inertia[i] = 0.0;
    }
}

void rebase(BoundarySet& set, const Particles& p) {
    for (size_t k = 0; k < set.members.size(); ++k)
        set.x0.col(static_cast<Index>(k)) = p.x.col(set.members[k]);
    for (AxisMotion& m : set.axis) m = AxisMotion{};
}

void place(const BoundarySet& set, Particles& p, double t) {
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
    bool any = false;
    for (const AxisMotion& m : set.axis) any = any || m.servo.has_value();
    if (!any) return;
    const Vec3 f = set.total_force(p);
    for (int a = 0; a < 3; ++a) {
        if (!set.axis[a].servo) continue;
        Servo& s = *set.axis[a].servo;
        const double error = s.load + s.push * f[a];
        s.speed = std::clamp(s.push * s.gain * error, -s.max_speed, s.max_speed);
        s.offset += s.speed * dt;
    }
}

}  // namespace gouge
