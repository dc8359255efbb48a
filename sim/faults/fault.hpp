// Faults, the exogenous events a mission injects into its world: an obstacle
// box, a closed door, a blocked corridor, a kidnap, a weakened wheel motor,
// and `clear`, which undoes an earlier fault. Read from the mission spec's
// JSON (`{"at": 40.0, "type": "block_path", "from": "wp2", "to": "wp3"}`).
#pragma once

#include "sim/world/world_spec.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace plansim::sim {

enum class FaultType { obstacle, close_door, block_path, clear, kidnap, motor };

struct FaultSpec {
  std::string id;             // empty: the simulation names it (f1, f2, ...)
  FaultType type = FaultType::obstacle;
  std::optional<double> at;   // sim time; none: now
  // obstacle: a box standing at `pose`; kidnap: where to (or `waypoint`).
  Pose2 pose;
  double length = 0.5, width = 0.5, height = 0.8;
  std::string door;           // close_door
  std::string from, to;       // block_path: the corridor between these waypoints
  std::string target;         // clear: the fault id to undo (JSON "fault" or "target")
  std::string waypoint;       // kidnap to this waypoint, when set
  std::string wheel;          // motor: left or right
  double factor = 1.0;        // motor: share of speed and torque left, in [0, 1]
};

class FaultError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws FaultError naming the field under `where` ("faults[2].door: ...").
// `noise` is the speech simulation's, not a world fault: it is refused here.
FaultSpec parse_fault(const nlohmann::json& value, const std::string& where = "fault");

std::string_view to_string(FaultType type);

}  // namespace plansim::sim
