#include "sim/faults/fault.hpp"

#include <cmath>

namespace plansim::sim {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& field, const std::string& what) {
  throw FaultError(where + "." + field + ": " + what);
}

std::string text(const json& v, const std::string& where, const std::string& field) {
  if (!v.contains(field)) fail(where, field, "missing");
  if (!v[field].is_string() || v[field].get<std::string>().empty()) fail(where, field, "expected a non-empty string");
  return v[field].get<std::string>();
}

double number(const json& v, const std::string& where, const std::string& field) {
  if (!v.contains(field)) fail(where, field, "missing");
  if (!v[field].is_number() || !std::isfinite(v[field].get<double>())) fail(where, field, "expected a number");
  return v[field].get<double>();
}

Pose2 pose(const json& v, const std::string& where, const std::string& field) {
  const json& p = v[field];
  if (!p.is_array() || (p.size() != 2 && p.size() != 3)) fail(where, field, "expected [x, y] or [x, y, yaw]");
  for (const auto& n : p)
    if (!n.is_number()) fail(where, field, "expected [x, y] or [x, y, yaw]");
  return {p[0].get<double>(), p[1].get<double>(), p.size() == 3 ? p[2].get<double>() : 0.0};
}

FaultType type_of(const std::string& name, const std::string& where) {
  if (name == "obstacle") return FaultType::obstacle;
  if (name == "close_door") return FaultType::close_door;
  if (name == "block_path") return FaultType::block_path;
  if (name == "clear") return FaultType::clear;
  if (name == "kidnap") return FaultType::kidnap;
  if (name == "motor") return FaultType::motor;
  if (name == "noise") fail(where, "type", "'noise' is a speech fault, not one of the world's");
  fail(where, "type", "unknown fault type '" + name + "' (known: obstacle, close_door, block_path, clear, kidnap, motor)");
}

}  // namespace

FaultSpec parse_fault(const json& v, const std::string& where) {
  if (!v.is_object()) throw FaultError(where + ": expected an object");
  FaultSpec f;
  f.type = type_of(text(v, where, "type"), where);
  if (v.contains("id")) f.id = text(v, where, "id");
  if (v.contains("at")) {
    f.at = number(v, where, "at");
    if (*f.at < 0) fail(where, "at", "must not be negative");
  }
  switch (f.type) {
    case FaultType::obstacle:
      if (!v.contains("pose")) fail(where, "pose", "missing");
      f.pose = pose(v, where, "pose");
      if (v.contains("size")) {
        const json& s = v["size"];
        if (!s.is_array() || s.size() < 2 || s.size() > 3 || !s[0].is_number() || !s[1].is_number() ||
            (s.size() == 3 && !s[2].is_number()))
          fail(where, "size", "expected [length, width] or [length, width, height]");
        f.length = s[0].get<double>();
        f.width = s[1].get<double>();
        if (s.size() == 3) f.height = s[2].get<double>();
        if (f.length <= 0 || f.width <= 0 || f.height <= 0) fail(where, "size", "must be positive");
      }
      break;
    case FaultType::close_door: f.door = text(v, where, "door"); break;
    case FaultType::block_path:
      f.from = text(v, where, "from");
      f.to = text(v, where, "to");
      break;
    case FaultType::clear: f.target = text(v, where, v.contains("fault") ? "fault" : "target"); break;
    case FaultType::kidnap:
      if (!v.contains("to")) fail(where, "to", "missing: a waypoint name or [x, y, yaw]");
      if (v["to"].is_string()) f.waypoint = text(v, where, "to");
      else f.pose = pose(v, where, "to");
      break;
    case FaultType::motor:
      f.wheel = text(v, where, "wheel");
      if (f.wheel != "left" && f.wheel != "right") fail(where, "wheel", "expected 'left' or 'right'");
      f.factor = number(v, where, "factor");
      if (f.factor < 0 || f.factor > 1) fail(where, "factor", "must lie in [0, 1]");
      break;
  }
  return f;
}

std::string_view to_string(FaultType type) {
  switch (type) {
    case FaultType::obstacle: return "obstacle";
    case FaultType::close_door: return "close_door";
    case FaultType::block_path: return "block_path";
    case FaultType::clear: return "clear";
    case FaultType::kidnap: return "kidnap";
    case FaultType::motor: return "motor";
  }
  return "?";
}

}  // namespace plansim::sim
