#pragma once
// A boundary set: particles whose motion is prescribed as a rigid translation of their reference
// positions, x_p(t) = x0_p + offset(t). Each axis of the offset is fixed, driven (velocity ramp,
// vibration, or both added), or held by a normal-load servo.
//
// The servo is massless and quasi-static (like ESyS-Particle's applyForceToWall): each step it
// moves the set along its axis at a speed proportional to the load error,
//   v = push * gain * (load + push * F),  |v| <= max_speed,
// where F is the force the rest of the system exerts on the set along the axis and `push` (+1 or
// -1) the direction in which the external load acts. At rest F * push = -load: the set carries
// exactly the load.
//
// A tethered set (tether > 0) is ESyS-Particle's driving plate bonded to its outer particles
// (NRotBondedWallPrms): the members are free particles (they translate, they do not rotate), each
// tied to its anchor x0 + offset(t) by a 3D spring of stiffness `tether`; the motion moves the
// anchors (the plate). On a servo axis the anchors are placed before every force evaluation where
// the springs carry exactly the load (ESyS's applyForceToWall: a massless plate in quasi-static
// balance), so the servo has no gain. The set's force is then the springs' pull on the plate.

#include "boundary/drive.hpp"
#include "contact/tether_spring.hpp"
#include "core/particles.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gouge {

struct Servo {
    double load = 0.0;       // external force magnitude (model units)
    double push = -1.0;      // direction of the load along the axis
    double gain = 0.0;       // speed per unit force error
    double max_speed = 0.0;  // cap on the servo speed
    // state
    double offset = 0.0;
    double speed = 0.0;
};

struct AxisMotion {
    std::optional<VelocityRamp> ramp;
    std::optional<Vibration> vibration;
    std::optional<Servo> servo;
};

struct BoundarySet {
    std::string name;
    std::vector<Index> members;  // ascending array positions
    Mat3X x0;                    // reference positions of the members
    AxisMotion axis[3];
    // false: the pairs and bonds between members are left out. The members move as one, so those
    // forces could only cancel in the set's total: a block made one rigid body costs only its
    // contacts with the rest.
    bool internal_forces = true;
    double tether = 0.0;  // > 0: members tied to their anchors by springs of this stiffness
    // state (tethered): the anchors' offset at the last force evaluation
    Vec3 anchor_offset = Vec3::Zero();

    bool tethered() const { return tether > 0.0; }

    Vec3 offset(double t) const;
    Vec3 velocity(double t) const;
    // The force the rest of the system exerts on the set: the sum of the forces on the members,
    // or, tethered, the springs' pull on the anchors at the last force evaluation.
    Vec3 total_force(const Particles& p) const;
    Vec3 mean_position(const Particles& p) const;
    bool has_servo() const;
    // Member k's share of total_force when tethered: the pull of its spring on the anchor.
    Vec3 tether_pull(size_t k, const Particles& p) const;
};

// Per particle: 1 + the index of its set when that set leaves out its internal forces, else 0.
// Empty when no set does.
std::vector<std::int32_t> rigid_bodies(const std::vector<BoundarySet>& sets, Index particle_count);

// Records the members' reference positions and makes them prescribed (inv_mass = inv_inertia = 0),
// or, tethered, translating only (inv_inertia = 0, inv_mass = 1 / mass).
void attach(BoundarySet& set, Particles& p);
// Makes the current positions (time t) the reference positions and clears the motion's
// accumulated state (x0 + offset(t) becomes the new x0, bit for bit the positions the members
// have now; tethered: the anchors' positions, placed for t as the next step would place them).
void rebase(BoundarySet& set, const Particles& p, double t);
// Places the members at time t and gives them the drive's velocity; zero angular velocity.
// Nothing for a tethered set (its members are integrated).
void place(const BoundarySet& set, Particles& p, double t);
// Advances the servos of the set by one step from the current forces (not tethered).
void update_servos(BoundarySet& set, const Particles& p, double dt);
// The same from the set's total force, summed elsewhere (a run spread over ranks).
void update_servos(BoundarySet& set, const Vec3& total_force, double dt);
// Tethered: places the anchors for time t from the members' positions (balancing the load on
// each servo axis: set.anchor_offset) and appends one Tether per member, in member order.
void place_anchors(BoundarySet& set, const Particles& p, double t);
// The sum over the members, in member order, of their displacement x - x0, from which
// place_anchors balances the anchors; and place_anchors from that sum over n members, summed
// elsewhere (a run spread over ranks).
Vec3 member_displacement(const BoundarySet& set, const Particles& p);
void place_anchors(BoundarySet& set, const Vec3& displacement, Index n, double t);
void anchor(BoundarySet& set, const Particles& p, double t, std::vector<Tether>& out);
// The second half of anchor: one Tether per member at its placed anchor, in member order.
void append_tethers(const BoundarySet& set, std::vector<Tether>& out);

}  // namespace gouge
