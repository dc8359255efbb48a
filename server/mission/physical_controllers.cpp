#include "server/mission/physical_controllers.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "planning/pddl/printer.hpp"
#include "sim/random/seed.hpp"

namespace plansim::mission {
namespace {

std::string binding(const ActionRequest& r, const std::string& parameter) {
    const auto& b = r.action->bindings();
    auto it = b.find(parameter);
    if (it == b.end()) throw std::invalid_argument(r.action->text() + " has no parameter " + parameter);
    return it->second;
}

// An execution that has failed before it began (a waypoint the world lacks).
class RefusedExecution : public ActionExecution {
public:
    explicit RefusedExecution(std::string reason) : reason_(std::move(reason)) {}
    double next_wake() const override { return 0; }
    Progress step(double) override { return Progress::failed(reason_); }
    void cancel(double) override {}

private:
    std::string reason_;
};

class NavigateExecution : public ActionExecution {
public:
    NavigateExecution(SimulatedWorld& world, const NavigateOptions& options, bool learns, std::string from,
                      std::string to, double now)
        : world_(world),
          options_(options),
          learns_(learns),
          from_(std::move(from)),
          to_(std::move(to)),
          next_(now + world.control_period()) {}

    double next_wake() const override { return next_; }

    Progress step(double now) override {
        next_ = now + world_.control_period();
        const sim::NavigationStatus& nav = world_.simulation().navigation();
        if (!failure_.empty()) return retreat(nav);
        if (nav.state == sim::NavigationState::running && nav.replans == 0) return Progress::running();
        if (nav.state == sim::NavigationState::reached) return check_arrival();
        failure_ = nav.state == sim::NavigationState::running
                       ? "the way from " + from_ + " to " + to_ + " is blocked (" + nav.reason + ")"
                       : "navigation " + std::string(sim::to_string(nav.state)) + ": " + nav.reason;
        learned_ = learned();
        // Recovery, as move_base's: back to where the action began, so that
        // the re-plan starts from a waypoint and the task planner picks the way round.
        if (from_.empty()) return Progress::failed(failure_, learned_);
        world_.simulation().navigate_to(from_);
        return Progress::running();
    }
    void cancel(double) override { world_.simulation().cancel_navigation(); }
    std::optional<double> progressed_at() const override {
        const sim::NavigationStatus& nav = world_.simulation().navigation();
        if (nav.state != sim::NavigationState::running) return std::nullopt;
        return nav.progress_at;
    }

private:
    Progress retreat(const sim::NavigationStatus& nav) const {
        if (nav.state == sim::NavigationState::running) return Progress::running();
        const std::string back = nav.state == sim::NavigationState::reached
                                     ? "; kenny went back to " + from_
                                     : "; going back to " + from_ + " failed too (" + nav.reason + ")";
        return Progress::failed(failure_ + back, learned_);
    }

    Progress check_arrival() const {
        const sim::Pose2 sensed = world_.simulation().pose_estimate().pose;
        const sim::Pose2 goal = world_.spec().waypoint(to_).pose;
        const double off = std::hypot(sensed.x - goal.x, sensed.y - goal.y);
        if (off <= options_.tolerance) return Progress::succeeded();
        std::ostringstream why;
        why << "navigation reached its goal but the sensed pose is " << off << " m from " << to_
            << " (tolerance " << options_.tolerance << " m)";
        return Progress::failed(why.str());
    }

    // The pairs of waypoints the map, with every fault as it stands, no
    // longer joins: this leg, and any other way into the goal.
    state::Changes learned() const {
        state::Changes out;
        if (!learns_) return out;
        auto cut = [&](const std::string& a, const std::string& b) {
            out.deletes.push_back({options_.connected_predicate, {{a}, {b}}});
            out.deletes.push_back({options_.connected_predicate, {{b}, {a}}});
        };
        cut(from_, to_);
        for (const sim::WaypointSpec& w : world_.spec().waypoints)
            if (w.name != to_ && w.name != from_ && !world_.simulation().distance(w.name, to_))
                cut(w.name, to_);
        return out;
    }

    SimulatedWorld& world_;
    const NavigateOptions& options_;
    bool learns_;
    std::string from_, to_;
    double next_;
    std::string failure_;     // why the drive failed, once it has
    state::Changes learned_;  // what the map showed then
};

class SpeakExecution : public ActionExecution {
public:
    SpeakExecution(double end, Progress result) : end_(end), result_(std::move(result)) {}
    double next_wake() const override { return end_; }
    Progress step(double now) override { return now < end_ ? Progress::running() : result_; }
    void cancel(double) override {}

private:
    double end_;
    Progress result_;
};

const sim::RoomSpec* room_of(const sim::WorldSpec& spec, const std::string& waypoint) {
    for (const sim::RoomSpec& r : spec.rooms)
        if (r.waypoint == waypoint) return &r;
    return nullptr;
}

std::string string_option(const nlohmann::json& o, const std::string& key, const std::string& field,
                          std::string fallback) {
    if (!o.contains(key)) return fallback;
    if (!o[key].is_string()) throw std::invalid_argument(field + "." + key + ": must be a string");
    return o[key].get<std::string>();
}

void no_other_options(const nlohmann::json& o, const std::vector<std::string>& known,
                      const std::string& field, const std::string& controller) {
    for (const auto& [key, value] : o.items())
        if (std::find(known.begin(), known.end(), key) == known.end())
            throw std::invalid_argument(field + "." + key + ": unknown option of the " + controller +
                                        " controller");
}

}  // namespace

NavigateOptions parse_navigate_options(const nlohmann::json& o, const std::string& field) {
    no_other_options(o, {"from_parameter", "to_parameter", "tolerance", "connected_predicate"}, field,
                     "navigate");
    NavigateOptions out;
    out.from_parameter = string_option(o, "from_parameter", field, out.from_parameter);
    out.to_parameter = string_option(o, "to_parameter", field, out.to_parameter);
    out.connected_predicate = string_option(o, "connected_predicate", field, out.connected_predicate);
    if (o.contains("tolerance")) {
        if (!o["tolerance"].is_number() || o["tolerance"].get<double>() <= 0)
            throw std::invalid_argument(field + ".tolerance: must be a positive number of metres");
        out.tolerance = o["tolerance"].get<double>();
    }
    return out;
}

int SpeakOptions::minutes_for(const std::string& waypoint) const {
    if (auto it = minutes_at.find(waypoint); it != minutes_at.end()) return it->second;
    if (auto it = minutes_at.find("*"); it != minutes_at.end()) return it->second;
    return minutes;
}

SpeakOptions parse_speak_options(const nlohmann::json& o, const std::string& field) {
    no_other_options(o, {"message", "minutes", "waypoint_parameter"}, field, "speak");
    SpeakOptions out;
    out.message = string_option(o, "message", field, out.message);
    out.waypoint_parameter = string_option(o, "waypoint_parameter", field, out.waypoint_parameter);
    if (o.contains("minutes")) {
        if (!o["minutes"].is_number_integer() || o["minutes"].get<int>() < 1 || o["minutes"].get<int>() > 99)
            throw std::invalid_argument(field + ".minutes: must be a whole number from 1 to 99");
        out.minutes = o["minutes"].get<int>();
    }
    try {
        speech::MessageTemplate(out.message, {}).text({"", out.minutes});
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(field + ".message: " + e.what());
    }
    return out;
}

NavigateController::NavigateController(SimulatedWorld& world, const pddl::Domain& domain,
                                       NavigateOptions options)
    : world_(world),
      options_(std::move(options)),
      learns_connections_(domain.find_predicate(options_.connected_predicate)) {}

std::unique_ptr<ActionExecution> NavigateController::execute(const ActionRequest& request) {
    const std::string to = binding(request, options_.to_parameter);
    std::string from;
    if (request.action->bindings().count(options_.from_parameter))
        from = binding(request, options_.from_parameter);
    try {
        world_.simulation().navigate_to(to);
    } catch (const std::out_of_range&) {
        return std::make_unique<RefusedExecution>("world " + world_.spec().name + " has no waypoint " + to);
    }
    return std::make_unique<NavigateExecution>(world_, options_, learns_connections_, from, to,
                                               request.start_time);
}

SpeakController::SpeakController(SimulatedWorld& world, SpeakOptions options,
                                 std::filesystem::path artifact_dir, ArtifactCallback add_artifact,
                                 ArtifactGate may_write, NotificationObserver on_spoken, std::uint64_t seed)
    : world_(world),
      options_(std::move(options)),
      artifact_dir_(std::move(artifact_dir)),
      add_artifact_(std::move(add_artifact)),
      may_write_(std::move(may_write)),
      on_spoken_(std::move(on_spoken)),
      seed_(seed) {}

std::unique_ptr<ActionExecution> SpeakController::execute(const ActionRequest& request) {
    if (request.action->arguments().empty())
        return std::make_unique<RefusedExecution>(request.action->text() + " names no waypoint to speak at");
    const std::string waypoint = options_.waypoint_parameter.empty()
                                     ? request.action->arguments().back()
                                     : binding(request, options_.waypoint_parameter);
    const double end = request.start_time + request.planned_duration;
    // Monitoring: the robot must really be in the room it speaks to.
    const sim::Pose2 at = world_.simulation().pose_estimate().pose;
    if (const sim::RoomSpec* room = room_of(world_.spec(), waypoint))
        if (at.x < room->min.x || at.x > room->max.x || at.y < room->min.y || at.y > room->max.y)
            return std::make_unique<SpeakExecution>(
                request.start_time,
                Progress::failed("kenny is not in " + room->name + " but at (" + pddl::format_number(at.x) +
                                 ", " + pddl::format_number(at.y) + ")"));
    speech::SpeechChannel& channel = world_.speech(options_.message);
    const speech::Utterance u =
        channel.say({"", options_.minutes_for(waypoint)}, {world_.snr_db_at(waypoint)},
                    sim::derive_seed(sim::derive_seed(seed_, sim::SeedStream::speech), request.id));
    nlohmann::json details = {{"said", u.text},
                              {"heard", u.transcript.text},
                              {"snr_db", world_.snr_db_at(waypoint)},
                              {"word_error_rate", u.check.word_error_rate}};
    on_spoken_({u.text, u.transcript.text, u.check.matched, request.start_time, u.spoken.seconds(), end});
    // Past the mission's artifact quota the words are still in the event, the sound is not kept.
    if (may_write_()) {
        const std::string stem = "speech_" + std::to_string(request.id) + "_" + waypoint;
        speech::write_artifacts(u, artifact_dir_, stem);
        details["audio_spoken"] = add_artifact_("audio", artifact_dir_ / (stem + ".spoken.wav"));
        details["audio_heard"] = add_artifact_("audio", artifact_dir_ / (stem + ".heard.wav"));
        details["transcript"] = add_artifact_("transcript", artifact_dir_ / (stem + ".txt"));
    }
    if (u.check.matched) return std::make_unique<SpeakExecution>(end, Progress::succeeded(details));
    return std::make_unique<SpeakExecution>(
        end, Progress::failed("the room did not hear the message: " + u.check.reason + " (heard \"" +
                                  u.transcript.text + "\" at " +
                                  pddl::format_number(world_.snr_db_at(waypoint)) + " dB SNR)",
                              {}, details));
}

}  // namespace plansim::mission
