#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "sim/random/seed.hpp"

namespace plansim::sim {
namespace {

std::string format(double v) {
    std::ostringstream out;
    out.precision(2);
    out << std::fixed << v;
    return out.str();
}

std::string where(Pose2 p) { return "(" + format(p.x) + ", " + format(p.y) + ")"; }

}  // namespace

Simulation::Simulation(std::shared_ptr<const World> world, SimulationOptions options)
    : world_(std::move(world)),
      options_(options),
      inflation_(options.robot.footprint_radius + options.clearance),
      physics_(world_->geometry(), options.robot, options.start.value_or(world_->spec().robot_start),
               std::uint32_t(derive_seed(options.seed, SeedStream::physics))),
      pose_sensor_(options.pose_sensor, options.robot.max_speed,
                   derive_seed(options.seed, SeedStream::pose_sensor)),
      navigator_(options.robot, options.navigation),
      true_map_(world_->static_map().inflated(inflation_)),
      robot_map_(true_map_) {
    if (options_.step <= 0 || options_.control_every < 1)
        throw std::invalid_argument("simulation step must be positive");
    estimate_ = pose_sensor_.measure(0, physics_.pose());
    record_trail();
}

void Simulation::step() {
    apply_due_faults();
    if (steps_ % std::uint64_t(options_.control_every) == 0) control();
    physics_.step(options_.step);
    ++steps_;
    record_contacts();
    record_trail();
}

void Simulation::advance(double seconds) {
    const auto target = steps_ + std::uint64_t(std::llround(seconds / options_.step));
    while (steps_ < target) step();
}

void Simulation::control() {
    const double now = time();
    estimate_ = pose_sensor_.measure(now, physics_.pose());
    if (const auto& jump = pose_sensor_.jump()) {
        moved_ = true;
        emit("kidnap_detected", "pose estimate jumped " + format(jump->distance) + " m from " +
                                    where(jump->from) + " to " + where(jump->to));
    }
    look_around(estimate_.pose);
    const double dt = options_.step * options_.control_every;
    const Twist twist = navigator_.update(now, dt, estimate_.pose, robot_map_, map_changed_, moved_);
    map_changed_ = moved_ = false;
    const double half_track = options_.robot.track / 2, r = options_.robot.wheel_radius;
    physics_.set_wheel_speeds((twist.linear - twist.angular * half_track) / r,
                              (twist.linear + twist.angular * half_track) / r);
    const NavigationStatus& s = navigator_.status();
    if (s.replans != reported_replans_ && s.state == NavigationState::running) emit("replanned", s.reason);
    reported_replans_ = s.replans;
    if (s.state != reported_state_ && s.state != NavigationState::running)
        emit("navigation_finished", std::string(to_string(s.state)) + ": " + s.reason);
    reported_state_ = s.state;
}

void Simulation::navigate_to(const std::string& waypoint) {
    const WaypointSpec& w = world_->spec().waypoint(waypoint);
    navigate_to(w.pose, w.name);
}

void Simulation::navigate_to(Pose2 goal, std::string name) {
    const double now = time();
    estimate_ = pose_sensor_.measure(now, physics_.pose());
    look_around(estimate_.pose);
    map_changed_ = false;
    navigator_.start(goal, name, now, estimate_.pose, robot_map_,
                     derive_seed(derive_seed(options_.seed, SeedStream::navigation), ++goals_));
    const NavigationStatus& s = navigator_.status();
    emit("navigation_started", (name.empty() ? where(goal) : name) + " from " + where(estimate_.pose));
    reported_replans_ = 0;
    reported_state_ = NavigationState::running;
    if (s.state != NavigationState::running) {
        emit("navigation_finished", std::string(to_string(s.state)) + ": " + s.reason);
        reported_state_ = s.state;
    }
}

void Simulation::cancel_navigation() { navigator_.cancel(time()); }

const NavigationStatus& Simulation::run_navigation(double limit) {
    const auto end = steps_ + std::uint64_t(std::llround(limit / options_.step));
    while (navigator_.running() && steps_ < end) step();
    // One more control period stops the wheels and reports the end.
    for (int i = 0; i < options_.control_every; ++i) step();
    return navigator_.status();
}

PoseEstimate Simulation::pose_estimate() const { return estimate_; }

std::string Simulation::fresh_id() {
    for (;;) {
        std::string id = "f" + std::to_string(next_id_++);
        const bool taken =
            std::any_of(active_.begin(), active_.end(), [&](const auto& f) { return f.id == id; }) ||
            std::any_of(scheduled_.begin(), scheduled_.end(), [&](const auto& f) { return f.second == id; });
        if (!taken) return id;
    }
}

std::string Simulation::inject(FaultSpec fault, const std::string& field) {
    // Check the names now, so a scheduled fault fails when it is given.
    check_fault(fault, world_->spec(), field);
    // A robot put inside a wall would be thrown out of it by the physics.
    if (fault.type == FaultType::kidnap && fault.waypoint.empty() &&
        world_->static_map()
            .inflated(options_.robot.footprint_radius)
            .occupied(Vec2{fault.pose.x, fault.pose.y}))
        throw FaultError(field + ".to", where(fault.pose) + " lies in or against an obstacle");
    const std::string id = fault.id.empty() ? fresh_id() : fault.id;
    if (fault.at && *fault.at > time()) {
        scheduled_.emplace_back(std::move(fault), id);
        std::stable_sort(scheduled_.begin(), scheduled_.end(),
                         [](const auto& a, const auto& b) { return *a.first.at < *b.first.at; });
    } else {
        apply(fault, id);
    }
    return id;
}

void Simulation::apply_due_faults() {
    while (!scheduled_.empty() && *scheduled_.front().first.at <= time() + 1e-12) {
        auto [fault, id] = scheduled_.front();
        scheduled_.erase(scheduled_.begin());
        try {
            apply(fault, id);
        } catch (const FaultError& e) {
            emit("fault_failed", id + ": " + e.what());
        }
    }
}

void Simulation::apply(const FaultSpec& fault, const std::string& id) {
    const WorldSpec& spec = world_->spec();
    ActiveFault active{id, fault, time(), {}};
    std::string detail;
    switch (fault.type) {
        case FaultType::obstacle:
            add_box(active, {id, "obstacle", fault.pose, fault.length, fault.width, fault.height});
            detail =
                "a box " + format(fault.length) + " × " + format(fault.width) + " m at " + where(fault.pose);
            break;
        case FaultType::close_door: {
            const DoorSpec& d = spec.door(fault.door);
            add_box(active, {id, "door", {d.center.x, d.center.y, d.yaw}, d.width + 0.1, 0.08, 2.0});
            detail = fault.door + " closed";
            break;
        }
        case FaultType::block_path: {
            const CorridorSpec& c = spec.corridor_between(fault.from, fault.to);
            add_box(active, {id,
                             "barrier",
                             {c.center.x, c.center.y, c.yaw + std::numbers::pi / 2},
                             c.width + 0.2,
                             0.3,
                             1.0});
            detail = "corridor " + c.name + " (" + fault.from + "–" + fault.to + ") blocked";
            break;
        }
        case FaultType::clear: return clear(fault.target);
        case FaultType::kidnap: {
            const Pose2 to = fault.waypoint.empty() ? fault.pose : spec.waypoint(fault.waypoint).pose;
            // The waypoint by name when the fault gave one: what the video's notice says.
            detail = "robot moved from " + where(physics_.pose()) + " to " +
                     (fault.waypoint.empty() ? "" : fault.waypoint + " ") + where(to);
            physics_.teleport(to);
            break;
        }
        case FaultType::motor:
            physics_.set_motor_factor(fault.wheel == "left" ? Wheel::left : Wheel::right, fault.factor);
            detail = fault.wheel + " motor at " + format(fault.factor * 100) + " %";
            break;
        case FaultType::noise:
            detail = noisy_waypoint(fault, spec) + " at " + format(fault.snr_db) + " dB";
            break;
    }
    if (fault.type != FaultType::kidnap) active_.push_back(std::move(active));
    emit("fault_applied", id + " " + std::string(to_string(fault.type)) + ": " + detail);
    if (fault.type != FaultType::noise) rebuild_maps();  // noise changes what is heard, not where one can go
}

std::optional<double> Simulation::next_fault_at() const {
    if (scheduled_.empty()) return std::nullopt;
    return scheduled_.front().first.at;
}

double Simulation::snr_db_at(const std::string& waypoint) const {
    // The latest noise fault in force there wins; clearing it uncovers the one before.
    for (auto it = active_.rbegin(); it != active_.rend(); ++it)
        if (it->spec.type == FaultType::noise && noisy_waypoint(it->spec, world_->spec()) == waypoint)
            return it->spec.snr_db;
    for (const RoomSpec& room : world_->spec().rooms)
        if (room.waypoint == waypoint && room.snr_db) return *room.snr_db;
    return options_.quiet_snr_db;
}

void Simulation::add_box(ActiveFault& fault, ObstacleBox box) {
    physics_.add_box(box.id, box.pose, box.length, box.width, box.height);
    fault.boxes.push_back(std::move(box));
}

void Simulation::clear(const std::string& id) {
    const auto it = std::find_if(active_.begin(), active_.end(), [&](const auto& f) { return f.id == id; });
    if (it == active_.end()) {
        const auto pending =
            std::find_if(scheduled_.begin(), scheduled_.end(), [&](const auto& f) { return f.second == id; });
        if (pending == scheduled_.end())
            throw FaultError("fault.fault", "no active or scheduled fault '" + id + "'");
        scheduled_.erase(pending);
        emit("fault_cleared", id + " (before it happened)");
        return;
    }
    for (const auto& box : it->boxes) {
        physics_.remove_box(box.id);
        seen_.erase(box.id);
    }
    if (it->spec.type == FaultType::motor)
        physics_.set_motor_factor(it->spec.wheel == "left" ? Wheel::left : Wheel::right, 1.0);
    active_.erase(it);
    emit("fault_cleared", id);
    rebuild_maps();
}

void Simulation::look_around(Pose2 pose) {
    bool found = false;
    for (const auto& fault : active_)
        for (const auto& box : fault.boxes) {
            if (seen_.count(box.id)) continue;
            const double reach = std::hypot(box.length, box.width) / 2;
            if (std::hypot(box.pose.x - pose.x, box.pose.y - pose.y) - reach > options_.sensor_range)
                continue;
            seen_.insert(box.id);
            emit("obstacle_seen", box.id + " (" + box.kind + ") at " + where(box.pose));
            found = true;
        }
    if (found) rebuild_maps();
}

void Simulation::rebuild_maps() {
    OccupancyGrid truth = world_->static_map(), known = world_->static_map();
    for (const auto& fault : active_)
        for (const auto& box : fault.boxes) {
            truth.fill_rectangle(box.pose, {box.length, box.width});
            if (seen_.count(box.id)) known.fill_rectangle(box.pose, {box.length, box.width});
        }
    true_map_ = truth.inflated(inflation_);
    robot_map_ = known.inflated(inflation_);
    fields_.clear();
    map_changed_ = true;
}

void Simulation::record_trail() {
    const Pose2 p = physics_.pose();
    if (trail_.empty() || std::hypot(p.x - trail_.back().x, p.y - trail_.back().y) >= options_.trail_spacing)
        trail_.push_back({p.x, p.y});
}

void Simulation::record_contacts() {
    std::set<std::string> now;
    for (const auto& c : physics_.bumper_contacts()) {
        if (!touching_.count(c.other) && !now.count(c.other))
            emit("bumper", "chassis touches " + c.other + " at " + where({c.x, c.y, 0}));
        now.insert(c.other);
    }
    touching_ = std::move(now);
}

void Simulation::emit(std::string type, std::string detail) {
    events_.push_back({time(), std::move(type), std::move(detail)});
}

std::vector<SimEvent> Simulation::take_events() { return std::exchange(events_, {}); }

const DistanceField& Simulation::field_from(const std::string& waypoint) const {
    const auto it = fields_.find(waypoint);
    if (it != fields_.end()) return it->second;
    const Pose2 p = world_->spec().waypoint(waypoint).pose;
    return fields_.emplace(waypoint, DistanceField(true_map_, {p.x, p.y})).first->second;
}

std::optional<double> Simulation::distance(const std::string& from, const std::string& to) const {
    const Pose2 b = world_->spec().waypoint(to).pose;
    return field_from(from).to({b.x, b.y});
}

DistanceTable Simulation::distances() const {
    DistanceTable table;
    const auto& waypoints = world_->spec().waypoints;
    for (const auto& w : waypoints) table.waypoints.push_back(w.name);
    for (const auto& from : waypoints) {
        const DistanceField& field = field_from(from.name);
        auto& row = table.metres.emplace_back();
        for (const auto& to : waypoints) row.push_back(field.to({to.pose.x, to.pose.y}));
    }
    return table;
}

WorldSnapshot Simulation::snapshot() const {
    WorldSnapshot s;
    s.time = time();
    s.robot = physics_.pose();
    s.left_wheel_angle = physics_.wheel_angle(Wheel::left);
    s.right_wheel_angle = physics_.wheel_angle(Wheel::right);
    s.estimate = estimate_;
    s.planned_path = navigator_.remaining_path(estimate_.pose);
    s.trail = trail_;
    for (const auto& fault : active_) {
        s.obstacles.insert(s.obstacles.end(), fault.boxes.begin(), fault.boxes.end());
        if (fault.spec.type == FaultType::close_door) s.closed_doors.push_back(fault.spec.door);
        if (fault.spec.type == FaultType::block_path)
            s.blocked_corridors.push_back(
                world_->spec().corridor_between(fault.spec.from, fault.spec.to).name);
    }
    s.navigation = navigator_.status();
    return s;
}

}  // namespace plansim::sim
