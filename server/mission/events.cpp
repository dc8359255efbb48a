#include "server/mission/events.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>

namespace plansim::mission {

std::string_view to_string(MissionStatus status) {
    switch (status) {
        case MissionStatus::queued: return "queued";
        case MissionStatus::planning: return "planning";
        case MissionStatus::executing: return "executing";
        case MissionStatus::replanning: return "replanning";
        case MissionStatus::succeeded: return "succeeded";
        case MissionStatus::partially_succeeded: return "partially_succeeded";
        case MissionStatus::failed: return "failed";
        case MissionStatus::cancelled: return "cancelled";
        case MissionStatus::interrupted: return "interrupted";
    }
    return "unknown";
}

std::optional<MissionStatus> parse_mission_status(std::string_view word) {
    for (MissionStatus s : kMissionStatuses)
        if (to_string(s) == word) return s;
    return std::nullopt;
}

bool is_final(MissionStatus status) {
    return status == MissionStatus::succeeded || status == MissionStatus::partially_succeeded ||
           status == MissionStatus::failed || status == MissionStatus::cancelled ||
           status == MissionStatus::interrupted;
}

nlohmann::json to_json(const MissionEvent& event) {
    return {{"seq", event.seq},
            {"sim_time", event.sim_time},
            {"wall_time", event.wall_time},
            {"type", event.type},
            {"data", event.data}};
}

std::string wall_clock_iso8601() {
    using namespace std::chrono;
    const auto now = system_clock::now();
    const auto ms = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
    const std::time_t seconds = system_clock::to_time_t(now);
    std::tm utc{};
    gmtime_r(&seconds, &utc);
    char text[80];
    std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                  utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, static_cast<int>(ms));
    return text;
}

void EventLog::record(double sim_time, std::string type, nlohmann::json data) {
    std::lock_guard lock(mutex_);
    MissionEvent event;
    event.seq = static_cast<std::int64_t>(events_.size());
    event.sim_time = sim_time;
    event.wall_time = wall_clock_iso8601();
    event.type = std::move(type);
    event.data = std::move(data);
    events_.push_back(event);
    if (tap_) tap_(event);
    sink_.on_event(event);  // a copy: a re-entrant record may grow events_
}

void EventLog::set_tap(std::function<void(const MissionEvent&)> tap) {
    std::lock_guard lock(mutex_);
    tap_ = std::move(tap);
}

std::size_t EventLog::size() const {
    std::lock_guard lock(mutex_);
    return events_.size();
}

std::vector<MissionEvent> EventLog::events() const {
    std::lock_guard lock(mutex_);
    return events_;
}

}  // namespace plansim::mission
