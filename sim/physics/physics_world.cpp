#include "sim/physics/physics_world.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace plansim::sim {
namespace {

static_assert(sizeof(dTriIndex) == sizeof(std::uint32_t), "ODE built with 16-bit triangle indices");

// Debian's ODE is built without ODE_EXT_mt_collisions: its triangle-mesh
// colliders keep their caches in process-wide objects. Collision, and making
// or removing objects, go through this lock; the quick step, the larger part
// of a step, runs unlocked (it draws from a per-thread generator, see
// ode_random.cpp, and on the world's own threading implementation).
std::mutex& ode_lock() {
    static std::mutex lock;
    return lock;
}

void ensure_ode_ready() {
    static std::once_flag init;
    std::call_once(init, [] { dInitODE2(0); });
    thread_local bool allocated = false;
    if (!allocated) allocated = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
}

constexpr int max_contacts = 8;

void set_yaw(dMatrix3 r, double yaw) { dRFromAxisAndAngle(r, 0, 0, 1, yaw); }

}  // namespace

PhysicsWorld::PhysicsWorld(const TriangleSoup& campus, const RobotSpec& robot, Pose2 start,
                           std::uint32_t seed)
    : spec_(robot), random_state_(seed) {
    std::lock_guard lock(ode_lock());
    ensure_ode_ready();
    world_ = dWorldCreate();
    // ODE's default is one self-threaded implementation for every world, whose
    // job lists break when two worlds step at once.
    threading_ = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_),
                                         threading_);
    dWorldSetGravity(world_, 0, 0, -9.81);
    dWorldSetERP(world_, 0.2);
    dWorldSetCFM(world_, 1e-6);
    dWorldSetQuickStepNumIterations(world_, 20);
    space_ = dSimpleSpaceCreate(nullptr);
    contacts_ = dJointGroupCreate(0);
    ground_ = dCreatePlane(space_, 0, 0, 1, 0);

    for (const auto& v : campus.vertices) campus_vertices_.insert(campus_vertices_.end(), {v[0], v[1], v[2]});
    for (const auto& t : campus.triangles) campus_indices_.insert(campus_indices_.end(), {t[0], t[1], t[2]});
    campus_data_ = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(campus_data_, campus_vertices_.data(), 3 * sizeof(dReal),
                                int(campus.vertices.size()), campus_indices_.data(),
                                int(campus_indices_.size()), 3 * sizeof(dTriIndex));
    campus_ = dCreateTriMesh(space_, campus_data_, nullptr, nullptr, nullptr);
    build_robot(start);
}

PhysicsWorld::~PhysicsWorld() {
    std::lock_guard lock(ode_lock());
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(space_);  // destroys its geoms
    dGeomTriMeshDataDestroy(campus_data_);
    dWorldDestroy(world_);
    dThreadingFreeImplementation(threading_);
}

void PhysicsWorld::build_robot(Pose2 start) {
    const RobotSpec& s = spec_;
    dMass mass;
    chassis_ = dBodyCreate(world_);
    dMassSetBoxTotal(&mass, s.chassis_mass, s.chassis_length, s.chassis_width, s.chassis_height);
    dBodySetMass(chassis_, &mass);
    chassis_geom_ = dCreateBox(space_, s.chassis_length, s.chassis_width, s.chassis_height);
    dGeomSetBody(chassis_geom_, chassis_);
    caster_geom_ = dCreateSphere(space_, s.caster_radius);
    dGeomSetBody(caster_geom_, chassis_);
    const double chassis_z = s.caster_radius + s.chassis_height / 2;
    dGeomSetOffsetPosition(caster_geom_, s.caster_x - s.chassis_offset_x, 0, s.caster_radius - chassis_z);

    for (int i = 0; i < 2; ++i) {
        wheels_[i] = dBodyCreate(world_);
        dMassSetCylinderTotal(&mass, s.wheel_mass, 2, s.wheel_radius, 0.018);  // axis along the wheel's y
        dBodySetMass(wheels_[i], &mass);
        // A sphere rolls on the plane with one steady contact; a cylinder's rim
        // contacts flicker between points and jitter the heading.
        wheel_geoms_[i] = dCreateSphere(space_, s.wheel_radius);
        dGeomSetBody(wheel_geoms_[i], wheels_[i]);
    }
    place_bodies(start);
    for (int i = 0; i < 2; ++i) {
        hinges_[i] = dJointCreateHinge(world_, nullptr);
        // Wheel first, then chassis: the motor's positive speed then drives forward.
        dJointAttach(hinges_[i], wheels_[i], chassis_);
        const dReal* p = dBodyGetPosition(wheels_[i]);
        dJointSetHingeAnchor(hinges_[i], p[0], p[1], p[2]);
        dJointSetHingeAxis(hinges_[i], -std::sin(start.yaw), std::cos(start.yaw), 0);
        dJointSetHingeParam(hinges_[i], dParamFMax, s.motor_torque);
        dJointSetHingeParam(hinges_[i], dParamVel, 0);
    }
}

void PhysicsWorld::place_bodies(Pose2 pose) {
    const RobotSpec& s = spec_;
    const double c = std::cos(pose.yaw), sn = std::sin(pose.yaw);
    dMatrix3 r;
    set_yaw(r, pose.yaw);
    const double chassis_z = s.caster_radius + s.chassis_height / 2;
    dBodySetPosition(chassis_, pose.x + c * s.chassis_offset_x, pose.y + sn * s.chassis_offset_x, chassis_z);
    dBodySetRotation(chassis_, r);
    for (int i = 0; i < 2; ++i) {
        const double side = i == 0 ? s.track / 2 : -s.track / 2;  // left wheel at +y in the robot's frame
        dBodySetPosition(wheels_[i], pose.x - sn * side, pose.y + c * side, s.wheel_radius);
        dBodySetRotation(wheels_[i], r);
    }
    for (dBodyID b : {chassis_, wheels_[0], wheels_[1]}) {
        dBodySetLinearVel(b, 0, 0, 0);
        dBodySetAngularVel(b, 0, 0, 0);
    }
}

void PhysicsWorld::step(double dt) {
    ensure_ode_ready();
    dRandSetSeed(random_state_);  // this thread's generator, set to this world's draws
    bumper_.clear();
    {
        std::lock_guard lock(ode_lock());
        dSpaceCollide(space_, this, &PhysicsWorld::near_callback);
    }
    dWorldQuickStep(world_, dt);
    dJointGroupEmpty(contacts_);
    random_state_ = dRandGetSeed();
}

void PhysicsWorld::near_callback(void* self, dGeomID a, dGeomID b) {
    static_cast<PhysicsWorld*>(self)->collide(a, b);
}

void PhysicsWorld::collide(dGeomID a, dGeomID b) {
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (!ba && !bb) return;  // static against static: the campus, the floor and fault boxes never move
    if (ba && bb) return;    // the robot's own parts
    dContactGeom found[max_contacts];
    const int n = dCollide(a, b, max_contacts, found, sizeof(dContactGeom));
    if (n == 0) return;
    const dGeomID moving = ba ? a : b, still = ba ? b : a;
    const bool rolling = moving == wheel_geoms_[0] || moving == wheel_geoms_[1];
    const bool caster = moving == caster_geom_;
    for (int i = 0; i < n; ++i) {
        dContact contact{};
        contact.geom = found[i];
        contact.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
        contact.surface.mu = rolling && still == ground_ ? 1.5 : (caster ? 0.0 : 0.3);
        contact.surface.soft_erp = 0.3;
        contact.surface.soft_cfm = 1e-5;
        dJointID j = dJointCreateContact(world_, contacts_, &contact);
        dJointAttach(j, dGeomGetBody(contact.geom.g1), dGeomGetBody(contact.geom.g2));
    }
    if (still != ground_ && moving == chassis_geom_) {
        std::string other = "static";
        for (const auto& [id, geom] : boxes_)
            if (geom == still) other = id;
        bumper_.push_back({found[0].pos[0], found[0].pos[1], other});
    }
}

void PhysicsWorld::set_wheel_speeds(double left, double right) {
    const double speed[2] = {left, right};
    for (int i = 0; i < 2; ++i) {
        dJointSetHingeParam(hinges_[i], dParamVel, speed[i] * motor_factor_[i]);
        dJointSetHingeParam(hinges_[i], dParamFMax, spec_.motor_torque * motor_factor_[i]);
    }
    dBodyEnable(chassis_);
}

void PhysicsWorld::set_motor_factor(Wheel wheel, double factor) {
    if (!(factor >= 0 && factor <= 1)) throw std::invalid_argument("motor factor must lie in [0, 1]");
    motor_factor_[wheel == Wheel::left ? 0 : 1] = factor;
}

Pose2 PhysicsWorld::pose() const {
    const dReal* p = dBodyGetPosition(chassis_);
    const dReal* r = dBodyGetRotation(chassis_);
    const double yaw = std::atan2(r[4], r[0]);
    return {p[0] - std::cos(yaw) * spec_.chassis_offset_x, p[1] - std::sin(yaw) * spec_.chassis_offset_x,
            yaw};
}

double PhysicsWorld::wheel_angle(Wheel wheel) const {
    return dJointGetHingeAngle(hinges_[wheel == Wheel::left ? 0 : 1]);
}

void PhysicsWorld::teleport(Pose2 pose) {
    std::lock_guard lock(ode_lock());
    place_bodies(pose);
}

void PhysicsWorld::add_box(const std::string& id, Pose2 centre, double length, double width, double height) {
    std::lock_guard lock(ode_lock());
    if (boxes_.count(id)) throw std::invalid_argument("a box '" + id + "' already stands in the world");
    dGeomID box = dCreateBox(space_, length, width, height);
    dGeomSetPosition(box, centre.x, centre.y, height / 2);
    dMatrix3 r;
    set_yaw(r, centre.yaw);
    dGeomSetRotation(box, r);
    boxes_[id] = box;
}

void PhysicsWorld::remove_box(const std::string& id) {
    std::lock_guard lock(ode_lock());
    const auto it = boxes_.find(id);
    if (it == boxes_.end()) throw std::invalid_argument("no box '" + id + "' in the world");
    dGeomDestroy(it->second);
    boxes_.erase(it);
}

}  // namespace plansim::sim
