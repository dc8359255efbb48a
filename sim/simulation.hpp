// One mission's simulated world: the physics, kenny, his pose sensor and
// navigation, and the faults injected so far, stepped on the simulation
// clock in fixed steps by whoever owns the clock (never on the wall clock).
// Everything follows from the seed: the same seed and the same calls give
// bit-identical poses, in any process. One thread uses a Simulation at a
// time (even its const members cache); several may run side by side.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sim/faults/fault.hpp"
#include "sim/loaded_world.hpp"
#include "sim/map/geodesic.hpp"
#include "sim/navigation/navigator.hpp"
#include "sim/physics/physics_world.hpp"
#include "sim/sensors/pose_sensor.hpp"

namespace plansim::sim {

struct SimulationOptions {
    std::uint64_t seed = 1;
    double step = 0.005;     // s per physics step
    int control_every = 10;  // steps per control period (20 Hz at 5 ms, like move_base)
    RobotSpec robot;
    double clearance = 0.12;  // m kept free beyond the robot's radius when planning
    NavigationOptions navigation;
    PoseSensorOptions pose_sensor;
    double sensor_range = 3.5;   // m: an obstacle a fault adds is known once this near (an LDS-01's range)
    double trail_spacing = 0.1;  // m between the trail's points
    std::optional<Pose2> start;  // default: the world's robot start
    double quiet_snr_db = 30;    // speech over noise in a room no noise fault touches
};

// Something that happened, for the mission's event log.
struct SimEvent {
    double time = 0;
    std::string type;  // fault_applied, fault_cleared, obstacle_seen, kidnap_detected, bumper,
                       // navigation_started, replanned, navigation_finished
    std::string detail;
};

// A box in the world that a fault put there, for physics, maps and renderer.
struct ObstacleBox {
    std::string id;                            // the fault's id
    std::string kind;                          // obstacle, door (a closed door), barrier (a blocked corridor)
    Pose2 pose;                                // centre on the floor
    double length = 0, width = 0, height = 0;  // along the box's yaw, across it, up
};

struct ActiveFault {
    std::string id;
    FaultSpec spec;
    double applied_at = 0;
    std::vector<ObstacleBox> boxes;
};

// What a renderer draws, as plain data.
struct WorldSnapshot {
    double time = 0;
    Pose2 robot;                                         // true pose
    double left_wheel_angle = 0, right_wheel_angle = 0;  // rad
    PoseEstimate estimate;
    Path planned_path;  // the untravelled part of the current path
    Path trail;         // where the robot has been
    std::vector<ObstacleBox> obstacles;
    std::vector<std::string> closed_doors, blocked_corridors;
    NavigationStatus navigation;
};

struct DistanceTable {
    std::vector<std::string> waypoints;
    std::vector<std::vector<std::optional<double>>> metres;  // [from][to]; nullopt: not connected
};

class Simulation {
public:
    explicit Simulation(std::shared_ptr<const World> world, SimulationOptions options = {});

    void step();
    // Steps until `seconds` more have passed.
    void advance(double seconds);
    double time() const { return double(steps_) * options_.step; }
    double step_size() const { return options_.step; }

    // Navigation: one goal at a time; a new goal replaces the current one.
    // Throws std::out_of_range for an unknown waypoint.
    void navigate_to(const std::string& waypoint);
    void navigate_to(Pose2 goal, std::string name = "");
    void cancel_navigation();
    const NavigationStatus& navigation() const { return navigator_.status(); }
    // Steps until the goal ends or `limit` s of sim time pass; the final status.
    const NavigationStatus& run_navigation(double limit);

    PoseEstimate pose_estimate() const;
    Pose2 true_pose() const { return physics_.pose(); }

    // Applies the fault now or, when spec.at lies ahead, at that sim time.
    // Returns its id. Throws FaultError for a fault that names nothing here
    // (an unknown door, corridor, waypoint, room or fault id), naming the
    // field under `where`.
    std::string inject(FaultSpec fault, const std::string& where = "fault");
    const std::vector<ActiveFault>& active_faults() const { return active_; }
    // When the next scheduled fault is due; none when nothing is scheduled.
    std::optional<double> next_fault_at() const;
    // Speech over noise at a waypoint, in dB, with the noise faults in force.
    double snr_db_at(const std::string& waypoint) const;

    // The events since the last call.
    std::vector<SimEvent> take_events();

    // Shortest collision-free path length between two waypoints with every
    // fault as it stands now (whether the robot has seen it or not).
    std::optional<double> distance(const std::string& from, const std::string& to) const;
    DistanceTable distances() const;

    WorldSnapshot snapshot() const;
    // Inflated maps: the world as it is, and as the robot knows it.
    const OccupancyGrid& true_map() const { return true_map_; }
    const OccupancyGrid& robot_map() const { return robot_map_; }
    const World& world() const { return *world_; }

private:
    void control();
    void apply_due_faults();
    void apply(const FaultSpec& fault, const std::string& id);
    void clear(const std::string& id);
    void add_box(ActiveFault& fault, ObstacleBox box);
    void look_around(Pose2 pose);
    void rebuild_maps();
    void record_trail();
    void record_contacts();
    std::string fresh_id();
    void emit(std::string type, std::string detail);

    std::shared_ptr<const World> world_;
    SimulationOptions options_;
    double inflation_;
    PhysicsWorld physics_;
    PoseSensor pose_sensor_;
    Navigator navigator_;
    std::uint64_t steps_ = 0;
    PoseEstimate estimate_;
    bool moved_ = false;  // the pose estimate jumped since the last control period
    bool map_changed_ = false;
    OccupancyGrid true_map_, robot_map_;
    std::vector<ActiveFault> active_;
    std::vector<std::pair<FaultSpec, std::string>> scheduled_;
    std::set<std::string> seen_;  // ids of boxes the robot has seen
    int next_id_ = 1;
    std::uint32_t goals_ = 0;
    Path trail_;
    std::set<std::string> touching_;
    std::vector<SimEvent> events_;
    // Distance fields on true_map_ by source waypoint, until the map changes.
    const DistanceField& field_from(const std::string& waypoint) const;
    mutable std::map<std::string, DistanceField> fields_;
    NavigationState reported_state_ = NavigationState::idle;
    int reported_replans_ = 0;
};

}  // namespace plansim::sim
