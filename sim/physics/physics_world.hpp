// The ODE world: the static campus as one triangle mesh, the ground plane,
// boxes that faults add, and kenny as three bodies (chassis, two wheels on
// hinge velocity motors, a caster ball on the chassis). One fixed step at a
// time; bit-identical for a seed, also when several worlds step in parallel
// threads: each world keeps its own random state and swaps it into the
// thread's generator around its quick step (ode_random.cpp), and only the
// collision pass, whose triangle-mesh caches ODE shares, takes a lock.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <ode/ode.h>

#include "sim/physics/robot_spec.hpp"
#include "sim/world/static_geometry.hpp"
#include "sim/world/world_spec.hpp"

namespace plansim::sim {

enum class Wheel { left, right };

// A contact between the robot's chassis and something other than the floor.
struct BumperContact {
    double x = 0, y = 0;  // world point
    std::string other;    // "static" (the campus) or the id of a fault's box
};

class PhysicsWorld {
public:
    PhysicsWorld(const TriangleSoup& campus, const RobotSpec& robot, Pose2 start, std::uint32_t seed);
    ~PhysicsWorld();
    PhysicsWorld(const PhysicsWorld&) = delete;
    PhysicsWorld& operator=(const PhysicsWorld&) = delete;

    void step(double dt);

    // Wheel speeds in rad/s (positive drives forward); clamped by the motors.
    void set_wheel_speeds(double left, double right);
    // A weakened motor reaches only `factor` of the commanded speed and torque.
    void set_motor_factor(Wheel wheel, double factor);

    Pose2 pose() const;  // of the axle's centre on the floor
    double wheel_angle(Wheel wheel) const;
    // Moves the whole robot, at rest, to `pose` (a kidnap).
    void teleport(Pose2 pose);

    // Static boxes standing on the floor, named by `id`.
    void add_box(const std::string& id, Pose2 centre, double length, double width, double height);
    void remove_box(const std::string& id);

    // Chassis contacts found in the last step.
    const std::vector<BumperContact>& bumper_contacts() const { return bumper_; }

private:
    static void near_callback(void* self, dGeomID a, dGeomID b);
    void collide(dGeomID a, dGeomID b);
    void build_robot(Pose2 start);
    void place_bodies(Pose2 pose);

    RobotSpec spec_;
    dWorldID world_ = nullptr;
    dThreadingImplementationID threading_ = nullptr;
    dSpaceID space_ = nullptr;
    dJointGroupID contacts_ = nullptr;
    dTriMeshDataID campus_data_ = nullptr;
    dGeomID campus_ = nullptr, ground_ = nullptr;
    std::vector<dReal> campus_vertices_;
    std::vector<dTriIndex> campus_indices_;
    dBodyID chassis_ = nullptr, wheels_[2] = {nullptr, nullptr};
    dGeomID chassis_geom_ = nullptr, caster_geom_ = nullptr, wheel_geoms_[2] = {nullptr, nullptr};
    dJointID hinges_[2] = {nullptr, nullptr};
    double motor_factor_[2] = {1.0, 1.0};
    std::map<std::string, dGeomID> boxes_;
    std::vector<BumperContact> bumper_;
    unsigned long random_state_;
};

}  // namespace plansim::sim
