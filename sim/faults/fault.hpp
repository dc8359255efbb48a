// Faults, the exogenous events a mission injects into its world: an obstacle
// box, a closed door, a blocked corridor, a kidnap, a weakened wheel motor,
// noise in a room (what the speech channel hears there), and `clear`, which
// undoes an earlier fault. Read once, strictly, from the JSON that clients
// write (`{"at": 40.0, "type": "block_path", "from": "wp2", "to": "wp3"}`),
// checked against the world before it is accepted, and passed down typed.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "sim/json/object_reader.hpp"
#include "sim/world/world_spec.hpp"

namespace plansim::sim {

enum class FaultType { obstacle, close_door, block_path, clear, kidnap, motor, noise };

struct FaultSpec {
    std::string id;  // empty: the simulation names it (f1, f2, ...)
    FaultType type = FaultType::obstacle;
    std::optional<double> at;  // sim time; none: now
    // obstacle: a box standing at `pose`; kidnap: where to (or `waypoint`).
    Pose2 pose;
    double length = 0.5, width = 0.5, height = 0.8;
    std::string door;      // close_door
    std::string from, to;  // block_path: the corridor between these waypoints
    std::string target;    // clear: the fault id to undo (JSON "fault" or "target")
    std::string waypoint;  // kidnap: to this waypoint, when set; noise: at this waypoint
    std::string room;      // noise: in this room (instead of a waypoint)
    double snr_db = 0;     // noise: speech over noise in the room, dB
    std::string wheel;     // motor: left or right
    double factor = 1.0;   // motor: share of speed and torque left, in [0, 1]
};

// A fault that does not fit; field() is the JSON path of the culprit
// ("faults[2].door").
class FaultError : public FieldError {
public:
    using FieldError::FieldError;
};

// Builders for code that injects faults (the fields above stay readable).
namespace faults {
FaultSpec obstacle(Pose2 pose, double length, double width, double height = 0.8);
FaultSpec close_door(std::string door);
FaultSpec block_path(std::string from, std::string to);
FaultSpec clear(std::string fault_id);
FaultSpec kidnap(std::string waypoint);
FaultSpec kidnap(Pose2 to);
FaultSpec motor(std::string wheel, double factor);
FaultSpec noise(std::string waypoint, double snr_db);
FaultSpec scheduled_at(double time, FaultSpec fault);
}  // namespace faults

// Throws FaultError naming the field under `where` ("faults[2].door"); a
// field the type does not take is an error too.
FaultSpec parse_fault(const nlohmann::json& value, const std::string& where = "fault");
// The fault in the form parse_fault reads.
nlohmann::json to_json(const FaultSpec& fault);

// Throws FaultError naming the field under `where` when the fault names a
// door, corridor, waypoint or room the world does not have.
void check_fault(const FaultSpec& fault, const WorldSpec& world, const std::string& where = "fault");
// The waypoint a noise fault makes noisy (its room's, when it names a room);
// throws FaultError naming `where`.room for a room the world lacks.
const std::string& noisy_waypoint(const FaultSpec& noise, const WorldSpec& world,
                                  const std::string& where = "");

std::string_view to_string(FaultType type);

}  // namespace plansim::sim
