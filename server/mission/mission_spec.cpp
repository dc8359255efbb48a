#include "server/mission/mission_spec.hpp"

#include <algorithm>
#include <array>

#include "server/mission/goal_order.hpp"

namespace plansim::mission {
namespace {

using nlohmann::json;
using sim::ObjectReader;

constexpr std::array kStrategies = {ReplanStrategy::none, ReplanStrategy::on_failure,
                                    ReplanStrategy::validate};

std::string strategy_names() {
    std::string out;
    for (ReplanStrategy s : kStrategies) out += (out.empty() ? "" : ", ") + std::string(to_string(s));
    return out;
}

ReplanStrategy strategy_of(const std::string& name) {
    for (ReplanStrategy s : kStrategies)
        if (to_string(s) == name) return s;
    throw SpecError("replan.strategy", "must be one of " + strategy_names() + ", not \"" + name + "\"");
}

template <typename T>
void read(std::optional<T> value, T& out) {
    if (value) out = std::move(*value);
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

// Each later goal must wait for an earlier one the spec names, and no goal
// may wait for itself.
void check_goal_order(const MissionSpec& spec) {
    if (!spec.goal_order.empty() && spec.goals.empty())
        throw SpecError("goal_order", "orders the spec's goals: give goals too");
    for (std::size_t i = 0; i < spec.goal_order.size(); ++i)
        for (const std::string& g : {spec.goal_order[i].first, spec.goal_order[i].second})
            if (!spec.goals.empty() && std::find(spec.goals.begin(), spec.goals.end(), g) == spec.goals.end())
                throw SpecError("goal_order[" + std::to_string(i) + "]",
                                g + " is not one of the spec's goals");
    if (const auto cycle = order_cycle(spec.goal_order))
        throw SpecError("goal_order", "the order has a cycle through " + cycle->second);
}

void read_goal_order(ObjectReader& r, MissionSpec& spec) {
    const json* order = r.find("goal_order");
    if (!order) return;
    if (!order->is_array()) throw SpecError("goal_order", "must be a list of [before, after] goal pairs");
    for (size_t i = 0; i < order->size(); ++i) {
        const json& pair = (*order)[i];
        if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !pair[1].is_string())
            throw SpecError("goal_order[" + std::to_string(i) + "]",
                            "must be a pair of goals such as [\"(notified wp1)\", \"(notified wp2)\"]");
        spec.goal_order.emplace_back(pair[0].get<std::string>(), pair[1].get<std::string>());
    }
    check_goal_order(spec);
}

void read_message(ObjectReader& r, MissionSpec& spec) {
    const json* v = r.find("message");
    if (!v) return;
    ObjectReader message(*v, "message");
    const json* minutes = message.find("minutes");
    auto check = [](const json& n, const std::string& field) {
        if (!n.is_number_integer() || n.get<int>() < 1 || n.get<int>() > 99)
            throw SpecError(field, "must be a whole number of minutes from 1 to 99");
        return n.get<int>();
    };
    if (minutes && minutes->is_object()) {
        for (const auto& [waypoint, n] : minutes->items())
            spec.message_minutes[waypoint] = check(n, "message.minutes." + waypoint);
    } else if (minutes) {
        spec.message_minutes["*"] = check(*minutes, "message.minutes");
    }
    message.finish();
}

void read_text(ObjectReader& r, MissionSpec& spec) {
    spec.text = r.string("text");
    if (spec.text) {
        if (spec.text->find_first_not_of(" \t\r\n") == std::string::npos)
            throw SpecError("text", "must say what the robot should do");
        for (const char* other : {"goals", "goal_order", "message"})
            if (r.has(other))
                throw SpecError("text", std::string("a mission said in text makes its own ") + other +
                                            ": give one or the other");
    }
    if (const json* from = r.find("from_text")) {
        if (!from->is_object()) throw SpecError("from_text", "must be an object");
        spec.from_text = *from;
    }
}

void read_replan(ObjectReader& r, MissionSpec& spec) {
    const json* v = r.find("replan");
    if (!v) return;
    ObjectReader replan(*v, "replan");
    if (auto strategy = replan.string("strategy")) spec.replan_strategy = strategy_of(*strategy);
    if (auto n = replan.integer("max_replans", 0, 1000)) spec.max_replans = static_cast<int>(*n);
    if (auto n = replan.integer("max_attempts_per_goal", 1, 1000))
        spec.max_attempts_per_goal = static_cast<int>(*n);
    read(replan.number("retry_delay_s", 0, 86400), spec.retry_delay_s);
    replan.finish();
}

void read_planner(ObjectReader& r, MissionSpec& spec) {
    const json* v = r.find("planner");
    if (!v) return;
    ObjectReader planner(*v, "planner");
    read(planner.number("time_limit_s", 0.001, 3600), spec.planner_time_limit_s);
    spec.planner_command = planner.string("command");
    if (spec.planner_command && (spec.planner_command->find("{domain}") == std::string::npos ||
                                 spec.planner_command->find("{problem}") == std::string::npos))
        throw SpecError("planner.command", "must contain {domain} and {problem}");
    planner.finish();
}

void read_dispatch(ObjectReader& r, MissionSpec& spec) {
    const json* v = r.find("dispatch");
    if (!v) return;
    ObjectReader dispatch(*v, "dispatch");
    read(dispatch.number("overrun_fraction", 0, 100), spec.overrun_fraction);
    read(dispatch.number("stall_s", 0.1, kForever), spec.stall_s);
    dispatch.finish();
}

void read_faults(ObjectReader& r, MissionSpec& spec) {
    const json* faults = r.find("faults");
    if (!faults) return;
    if (!faults->is_array()) throw SpecError("faults", "must be a list of fault objects");
    for (size_t i = 0; i < faults->size(); ++i) {
        sim::FaultSpec fault = sim::parse_fault((*faults)[i], "faults[" + std::to_string(i) + "]");
        if (fault.id.empty()) fault.id = "fault" + std::to_string(i + 1);
        if (!fault.at) fault.at = 0;
        spec.faults.push_back(std::move(fault));
    }
}

void read_render(ObjectReader& r, MissionSpec& spec) {
    const json* v = r.find("render");
    if (!v) return;
    ObjectReader render(*v, "render");
    RenderSpec& out = spec.render;
    out.video = render.boolean("video");
    if (auto w = render.integer("width", 16, 4096)) out.width = static_cast<int>(*w);
    if (auto h = render.integer("height", 16, 4096)) out.height = static_cast<int>(*h);
    read(render.boolean("antialiasing"), out.antialiasing);
    read(render.number("fps", 0.1, 120), out.fps);
    read(render.number("playback_speed", 0.01, 1000), out.playback_speed);
    read(render.string("camera"), out.camera);
    read(render.number("snapshot_every_s", 0, kForever), out.snapshot_every_s);
    render.finish();
}

}  // namespace

MissionSpec parse_mission_spec(const nlohmann::json& body) try {
    MissionSpec spec;
    ObjectReader r(body, "");
    read(r.string("world"), spec.world);
    if (spec.world.empty() || spec.world.find_first_of("/\\") != std::string::npos ||
        spec.world.front() == '.')
        throw SpecError("world", "must be the name of a world folder, not \"" + spec.world + "\"");
    read_text(r, spec);
    read_goals(r, spec);
    read_goal_order(r, spec);
    read_message(r, spec);
    spec.domain = r.string("domain");
    spec.problem = r.string("problem");
    if (spec.domain.has_value() != spec.problem.has_value())
        throw SpecError(spec.domain ? "problem" : "domain",
                        "domain and problem come together: a mission's own model needs both");
    read_replan(r, spec);
    read_planner(r, spec);
    read_dispatch(r, spec);
    read_faults(r, spec);
    read_render(r, spec);
    read(r.unsigned_integer("seed"), spec.seed);
    r.finish();
    return spec;
} catch (const sim::FieldError& e) {
    throw SpecError(e);
}

std::string_view to_string(ReplanStrategy strategy) {
    switch (strategy) {
        case ReplanStrategy::none: return "none";
        case ReplanStrategy::on_failure: return "on_failure";
        case ReplanStrategy::validate: return "validate";
    }
    return "?";
}

nlohmann::json to_json(const MissionSpec& spec) {
    json faults = json::array();
    for (const sim::FaultSpec& f : spec.faults) faults.push_back(sim::to_json(f));
    json out = {
        {"world", spec.world},
        {"goals", spec.goals},
        {"replan",
         {{"strategy", to_string(spec.replan_strategy)},
          {"max_replans", spec.max_replans},
          {"max_attempts_per_goal", spec.max_attempts_per_goal}}},
        {"planner", {{"time_limit_s", spec.planner_time_limit_s}}},
        {"dispatch", {{"overrun_fraction", spec.overrun_fraction}, {"stall_s", spec.stall_s}}},
        {"faults", faults},
        {"render",
         {{"width", spec.render.width},
          {"height", spec.render.height},
          {"antialiasing", spec.render.antialiasing},
          {"fps", spec.render.fps},
          {"playback_speed", spec.render.playback_speed},
          {"camera", spec.render.camera},
          {"snapshot_every_s", spec.render.snapshot_every_s}}},
        {"seed", spec.seed},
    };
    if (spec.render.video) out["render"]["video"] = *spec.render.video;  // unset stays unset
    if (!spec.goal_order.empty()) {
        out["goal_order"] = json::array();
        for (const auto& [before, after] : spec.goal_order) out["goal_order"].push_back({before, after});
    }
    if (!spec.message_minutes.empty()) {
        json minutes = json::object();
        for (const auto& [waypoint, n] : spec.message_minutes) minutes[waypoint] = n;
        out["message"] = {{"minutes", minutes}};
    }
    if (spec.text) out["text"] = *spec.text;
    if (spec.from_text) out["from_text"] = *spec.from_text;
    if (spec.planner_command) out["planner"]["command"] = *spec.planner_command;
    if (spec.domain) out["domain"] = *spec.domain;
    if (spec.problem) out["problem"] = *spec.problem;
    return out;
}

}  // namespace plansim::mission
