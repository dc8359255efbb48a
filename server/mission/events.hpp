// What a mission reports as it goes: its status, and every step of the loop as
// an event in ROSPlan's vocabulary (plan_found, action_dispatched,
// action_enabled, action_achieved, action_failed, precondition_false,
// action_late, action_cancelled, fact_added, fact_removed, fluent_set,
// replan, plan_invalid, fault_injected, status_changed, mission_finished).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace plansim::mission {

enum class MissionStatus {
    queued,
    planning,
    executing,
    replanning,
    succeeded,
    partially_succeeded,  // goals dropped as unachievable, every other goal achieved
    failed,
    cancelled,
    interrupted
};

// Every status, in the order a mission may pass through them: the one list
// the store, the routes and the OpenAPI document's MissionStatus follow.
inline constexpr std::array kMissionStatuses = {
    MissionStatus::queued,     MissionStatus::planning,  MissionStatus::executing,
    MissionStatus::replanning, MissionStatus::succeeded, MissionStatus::partially_succeeded,
    MissionStatus::failed,     MissionStatus::cancelled, MissionStatus::interrupted};
std::string_view to_string(MissionStatus status);
// None for a word that names no status.
std::optional<MissionStatus> parse_mission_status(std::string_view word);
bool is_final(MissionStatus status);

struct MissionEvent {
    std::int64_t seq = 0;   // 0, 1, 2... within the mission
    double sim_time = 0;    // seconds on the mission's clock
    std::string wall_time;  // ISO-8601 UTC with milliseconds, "2026-12-12T14:03:07.123Z"
    std::string type;
    nlohmann::json data = nlohmann::json::object();
};

nlohmann::json to_json(const MissionEvent& event);

// Told of each event as it happens, on the thread that caused it (the
// mission's worker, or an HTTP thread posting an exogenous update).
class EventSink {
public:
    virtual ~EventSink() = default;
    virtual void on_event(const MissionEvent& event) = 0;
};

// Numbers the events of one mission, stamps them with the wall clock, keeps
// them and hands each to the sink. Thread-safe; the sink is called under the
// log's lock, so it sees events in sequence order. The lock is recursive: a
// sink on the mission's thread may post to the knowledge base, whose change
// events come back here.
class EventLog {
public:
    explicit EventLog(EventSink& sink) : sink_(sink) {}

    void record(double sim_time, std::string type, nlohmann::json data = nlohmann::json::object());
    // Also told of every event, before the sink (the mission's own HUD).
    void set_tap(std::function<void(const MissionEvent&)> tap);
    std::vector<MissionEvent> events() const;
    std::size_t size() const;

private:
    EventSink& sink_;
    std::function<void(const MissionEvent&)> tap_;
    mutable std::recursive_mutex mutex_;
    std::vector<MissionEvent> events_;
};

// The current wall-clock time, as MissionEvent::wall_time writes it.
std::string wall_clock_iso8601();

}  // namespace plansim::mission
