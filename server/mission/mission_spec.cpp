#include "server/mission/mission_spec.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace plansim::mission {
namespace {

using nlohmann::json;

// Reads one JSON object, field by field, remembering which it consumed so
// that a field left over (a typo) is reported.
class ObjectReader {
public:
    ObjectReader(const json& object, std::string path) : object_(object), path_(std::move(path)) {
        if (!object_.is_object()) throw SpecError(display(), "must be a JSON object");
    }

    const json* find(const std::string& key) {
        seen_.insert(key);
        auto it = object_.find(key);
        return it == object_.end() || it->is_null() ? nullptr : &*it;
    }
    std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

    void read(const std::string& key, std::string& out) {
        if (const json* v = find(key)) {
            if (!v->is_string()) throw SpecError(field(key), "must be a string");
            out = v->get<std::string>();
        }
    }
    void read(const std::string& key, std::optional<std::string>& out) {
        std::string value;
        if (find(key)) {
            read(key, value);
            out = value;
        }
    }
    void read(const std::string& key, bool& out) {
        if (const json* v = find(key)) {
            if (!v->is_boolean()) throw SpecError(field(key), "must be true or false");
            out = v->get<bool>();
        }
    }
    void read(const std::string& key, double& out, double min, double max) {
        if (const json* v = find(key)) {
            if (!v->is_number()) throw SpecError(field(key), "must be a number");
            const double d = v->get<double>();
            if (!std::isfinite(d) || d < min || d > max)
                throw SpecError(field(key), "must be between " + number(min) + " and " + number(max));
            out = d;
        }
    }
    void read(const std::string& key, int& out, int min, int max) {
        if (const json* v = find(key)) {
            if (!v->is_number_integer()) throw SpecError(field(key), "must be an integer");
            const auto i = v->get<std::int64_t>();
            if (i < min || i > max)
                throw SpecError(field(key), "must be between " + std::to_string(min) + " and " +
                                                std::to_string(max));
            out = static_cast<int>(i);
        }
    }
    void read(const std::string& key, std::uint64_t& out) {
        if (const json* v = find(key)) {
            if (!v->is_number_unsigned())
                throw SpecError(field(key), "must be a non-negative integer");
            out = v->get<std::uint64_t>();
        }
    }

    // Every field not consumed: the first one is an error.
    void finish() const {
        for (const auto& [key, value] : object_.items())
            if (!seen_.count(key)) throw SpecError(field(key), "unknown field");
    }
    // The fields not consumed, for a fault's type-specific arguments.
    json rest() const {
        json out = json::object();
        for (const auto& [key, value] : object_.items())
            if (!seen_.count(key)) out[key] = value;
        return out;
    }

private:
    static std::string number(double d) {
        json j = d;
        return j.dump();
    }
    std::string display() const { return path_.empty() ? "(mission spec)" : path_; }

    const json& object_;
    std::string path_;
    std::set<std::string> seen_;
};

const std::vector<std::string> kStrategies = {"none", "on_failure", "validate"};
const std::vector<std::string> kFaultTypes = {"block_path", "close_door", "clear",
                                              "noise", "kidnap", "motor"};

bool one_of(const std::string& value, const std::vector<std::string>& allowed) {
    return std::find(allowed.begin(), allowed.end(), value) != allowed.end();
}

std::string joined(const std::vector<std::string>& words) {
    std::string out;
    for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
    return out;
}

constexpr double kForever = 1e9;  // seconds: a bound no mission reaches

void read_goals(ObjectReader& r, MissionSpec& spec) {
    const json* goals = r.find("goals");
    if (!goals) return;
    if (!goals->is_array()) throw SpecError("goals", "must be a list of PDDL goal strings");
    for (size_t i = 0; i < goals->size(); ++i) {
        const json& g = (*goals)[i];
        const std::string field = "goals[" + std::to_string(i) + "]";
        if (!g.is_string()) throw SpecError(field, "must be a string such as \"(notified wp1)\"");
        spec.goals.push_back(g.get<std::string>());
    }
}

void read_replan(ObjectReader& r, MissionSpec& spec) {
    const json* v = r.find("replan");
    if (!v) return;
    ObjectReader replan(*v, "replan");
    replan.read("strategy", spec.replan_strategy);
    if (!one_of(spec.replan_strategy, kStrategies))
        throw SpecError("replan.strategy", "must be one of " + joined(kStrategies) + ", not \"" +
                                               spec.replan_strategy + "\"");
    replan.read("max_replans", spec.max_replans, 0, 1000);
    replan.finish();
}

void read_planner(ObjectReader& r, MissionSpec& spec) {
    const json* v = r.find("planner");
    if (!v) return;
    ObjectReader planner(*v, "planner");
    planner.read("time_limit_s", spec.planner_time_limit_s, 0.001, 3600);
    planner.read("command", spec.planner_command);
    if (spec.planner_command && (spec.planner_command->find("{domain}") == std::string::npos ||
                                 spec.planner_command->find("{problem}") == std::string::npos))
        throw SpecError("planner.command", "must contain {domain} and {problem}");
    planner.finish();
}

void read_dispatch(ObjectReader& r, MissionSpec& spec) {
    const json* v = r.find("dispatch");
    if (!v) return;
    ObjectReader dispatch(*v, "dispatch");
    dispatch.read("overrun_fraction", spec.overrun_fraction, 0, 100);
    dispatch.finish();
}

void read_faults(ObjectReader& r, MissionSpec& spec) {
    const json* faults = r.find("faults");
    if (!faults) return;
    if (!faults->is_array()) throw SpecError("faults", "must be a list of fault objects");
    for (size_t i = 0; i < faults->size(); ++i) {
        const std::string path = "faults[" + std::to_string(i) + "]";
        ObjectReader f((*faults)[i], path);
        FaultSpec fault;
        fault.id = "fault" + std::to_string(i + 1);
        f.read("id", fault.id);
        f.read("at", fault.at, 0, kForever);
        f.read("type", fault.type);
        if (fault.type.empty()) throw SpecError(path + ".type", "is required");
        if (!one_of(fault.type, kFaultTypes))
            throw SpecError(path + ".type",
                            "must be one of " + joined(kFaultTypes) + ", not \"" + fault.type + "\"");
        fault.args = f.rest();
        spec.faults.push_back(std::move(fault));
    }
}

void read_render(ObjectReader& r, MissionSpec& spec) {
    const json* v = r.find("render");
    if (!v) return;
    ObjectReader render(*v, "render");
    RenderSpec& out = spec.render;
    render.read("video", out.video);
    render.read("width", out.width, 16, 4096);
    render.read("height", out.height, 16, 4096);
    render.read("fps", out.fps, 0.1, 120);
    render.read("playback_speed", out.playback_speed, 0.01, 1000);
    render.read("camera", out.camera);
    render.read("snapshot_every_s", out.snapshot_every_s, 0, kForever);
    render.finish();
}

}  // namespace

MissionSpec parse_mission_spec(const nlohmann::json& body) {
    MissionSpec spec;
    ObjectReader r(body, "");
    r.read("world", spec.world);
    if (spec.world.empty() || spec.world.find_first_of("/\\") != std::string::npos ||
        spec.world.front() == '.')
        throw SpecError("world", "must be the name of a world folder, not \"" + spec.world + "\"");
    read_goals(r, spec);
    r.read("domain", spec.domain);
    r.read("problem", spec.problem);
    if (spec.domain.has_value() != spec.problem.has_value())
        throw SpecError(spec.domain ? "problem" : "domain",
                        "domain and problem come together: a mission's own model needs both");
    read_replan(r, spec);
    read_planner(r, spec);
    read_dispatch(r, spec);
    read_faults(r, spec);
    read_render(r, spec);
    r.read("seed", spec.seed);
    r.finish();
    return spec;
}

nlohmann::json to_json(const MissionSpec& spec) {
    json faults = json::array();
    for (const FaultSpec& f : spec.faults) {
        json j = f.args;
        j["id"] = f.id;
        j["at"] = f.at;
        j["type"] = f.type;
        faults.push_back(j);
    }
    json out = {
        {"world", spec.world},
        {"goals", spec.goals},
        {"replan", {{"strategy", spec.replan_strategy}, {"max_replans", spec.max_replans}}},
        {"planner", {{"time_limit_s", spec.planner_time_limit_s}}},
        {"dispatch", {{"overrun_fraction", spec.overrun_fraction}}},
        {"faults", faults},
        {"render",
         {{"video", spec.render.video},
          {"width", spec.render.width},
          {"height", spec.render.height},
          {"fps", spec.render.fps},
          {"playback_speed", spec.render.playback_speed},
          {"camera", spec.render.camera},
          {"snapshot_every_s", spec.render.snapshot_every_s}}},
        {"seed", spec.seed},
    };
    if (spec.planner_command) out["planner"]["command"] = *spec.planner_command;
    if (spec.domain) out["domain"] = *spec.domain;
    if (spec.problem) out["problem"] = *spec.problem;
    return out;
}

}  // namespace plansim::mission
