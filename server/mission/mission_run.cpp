#include "server/mission/mission_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "planning/knowledge/problem_generator.hpp"
#include "planning/pddl/model.hpp"
#include "planning/pddl/printer.hpp"
#include "planning/planner/external_planner.hpp"
#include "planning/planner/goal_reachability.hpp"
#include "planning/planner/planner.hpp"
#include "server/mission/dispatcher.hpp"
#include "server/mission/knowledge_writer.hpp"
#include "server/mission/mission_recording.hpp"
#include "server/mission/physical_controllers.hpp"
#include "server/mission/plan_monitor.hpp"
#include "server/mission/planner_json.hpp"
#include "server/mission/pose_sensing.hpp"
#include "server/mission/simulated_world.hpp"
#include "server/mission/symbolic_controller.hpp"
#include "server/mission/unreachable_cause.hpp"

namespace plansim::mission {
namespace {

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path);
    // Named within its world's folder: a mission's reason never shows the server's paths.
    if (!in)
        throw WorldError((path.parent_path().filename() / path.filename()).string() + ": cannot be read");
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

std::string describe(const DispatchFailure& f) {
    if (f.cause == "plan_invalid") return "the rest of the plan no longer holds: " + f.reason;
    return f.cause + " " + f.action + ": " + f.reason;
}

constexpr auto kArtifactMeasureEvery = std::chrono::milliseconds(250);

}  // namespace

std::uint64_t folder_bytes(const std::filesystem::path& folder) {
    std::uint64_t total = 0;
    std::error_code ec;
    for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
        std::error_code size_ec;
        if (it->is_regular_file(size_ec)) total += it->file_size(size_ec);
    }
    return total;
}

struct MissionRun::Execution {
    enum class End { goals_reached, plan_done, failed, cancelled };
    End end = End::plan_done;
    std::string reason;
    std::optional<DispatchFailure> failure;
};

MissionRun::MissionRun(MissionSpec spec, std::filesystem::path world_dir, std::filesystem::path artifact_dir,
                       EventSink& sink)
    : spec_(std::move(spec)),
      world_(load_world(world_dir)),
      artifact_dir_(std::move(artifact_dir)),
      log_(sink),
      ledger_(spec_.max_attempts_per_goal, log_) {
    std::string domain_text, problem_text, domain_file = "domain", problem_file = "problem";
    if (spec_.domain) {
        domain_text = *spec_.domain;
        problem_text = *spec_.problem;
    } else if (world_.domain) {
        domain_text = read_text(*world_.domain);
        problem_text = read_text(*world_.problem);
        domain_file = world_.domain->string();
        problem_file = world_.problem->string();
    } else {
        throw SpecError("domain", "world " + world_.name +
                                      " has no PDDL model: the mission must bring a domain and a problem");
    }
    pddl::Model model;
    try {
        model = pddl::load_model(domain_text, domain_file, problem_text, problem_file, spec_.goals);
    } catch (const pddl::ModelError& e) {
        throw SpecError(e);
    }
    try {
        kb_ = std::make_unique<knowledge::KnowledgeBase>(std::move(model.domain), model.problem);
    } catch (const std::exception& e) {
        throw SpecError("problem", e.what());
    }
    if (!spec_.goals.empty()) {
        kb_->clear_goals();
        for (std::size_t i = 0; i < model.goals.size(); ++i) try {
                kb_->add_goal(model.goals[i]);
            } catch (const knowledge::KnowledgeError& e) {
                throw SpecError("goals[" + std::to_string(i) + "]", e.what());
            }
        ledger_.set_order(ordered_goals(model.goals));
    }
    if (world_.simulated) {
        simulated_ = std::make_unique<SimulatedWorld>(world_dir / "world.json", spec_.seed);
        for (std::size_t i = 0; i < spec_.faults.size(); ++i)
            simulated_->inject(spec_.faults[i], "faults[" + std::to_string(i) + "]");
        if (!world_.sensing.empty())
            sensing_ =
                std::make_unique<PoseSensing>(world_.sensing, kb_->domain(), simulated_->spec().robot_name);
        // Video on unless the spec turns it off: the mission's video is what a user watches first.
        if (spec_.render.video.value_or(true) || spec_.render.snapshot_every_s > 0) {
            recording_ =
                std::make_unique<MissionRecording>(spec_.render, world_dir / "world.json", artifact_dir_);
            log_.set_tap([recording = recording_.get()](const MissionEvent& e) { recording->on_event(e); });
        }
    } else if (spec_.render.video.value_or(false) || spec_.render.snapshot_every_s > 0) {
        throw SpecError("render", "world " + world_.name + " has no physical geometry to render");
    } else if (!spec_.faults.empty()) {
        throw SpecError("faults[0].type", std::string(sim::to_string(spec_.faults[0].type)) +
                                              " needs a simulated world; " + world_.name +
                                              " has no physical geometry");
    }
    bind_controllers();
    std::filesystem::create_directories(artifact_dir_);
}

MissionRun::~MissionRun() = default;

// The spec's goal order in the ledger's words: each goal as the parser read it.
std::vector<std::pair<std::string, std::string>> MissionRun::ordered_goals(
    const std::vector<pddl::Condition>& goals) const {
    auto text = [&](const std::string& goal) {
        const auto at = std::find(spec_.goals.begin(), spec_.goals.end(), goal) - spec_.goals.begin();
        return pddl::to_pddl(goals.at(static_cast<std::size_t>(at)));
    };
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [before, after] : spec_.goal_order) out.emplace_back(text(before), text(after));
    return out;
}

// The world's message, saying the minutes the mission asks for where it asks.
SpeakOptions MissionRun::speak_options(const nlohmann::json& options, const std::string& field) const {
    SpeakOptions out = parse_speak_options(options, field);
    out.minutes_at = spec_.message_minutes;
    return out;
}

void MissionRun::bind_controllers() {
    for (const std::string& op : kb_->operators()) {
        const ControllerConfig config = world_.controller_for(op);
        const std::string field = (world_.dir / "world.json").string() + ": controllers." +
                                  (world_.controllers.count(op) ? op : std::string("*"));
        if (config.type != "symbolic" && !simulated_)
            throw WorldError(field + ".type: the " + config.type + " controller (operator " + op +
                             ") needs a simulated world; " + world_.name + " has no physical geometry");
        try {
            if (config.type == "navigate")
                controllers_[op] = std::make_unique<NavigateController>(
                    *simulated_, kb_->domain(), parse_navigate_options(config.options, field));
            else if (config.type == "speak")
                controllers_[op] = std::make_unique<SpeakController>(
                    *simulated_, speak_options(config.options, field), artifact_dir_,
                    [this](const std::string& kind, const std::filesystem::path& path) {
                        std::lock_guard lock(records_mutex_);
                        artifacts_.push_back({kind, path, clock_.now()});
                        return "artifacts/" + std::to_string(artifacts_.size() - 1);
                    },
                    [this] { return artifacts_open(true); },
                    [this](const SpokenNotification& n) {
                        if (recording_) recording_->on_spoken(n);
                    },
                    spec_.seed);
            else
                controllers_[op] = std::make_unique<SymbolicController>(
                    parse_symbolic_options(config.options, field), spec_.seed);
        } catch (const std::invalid_argument& e) {
            throw WorldError(e.what());
        }
    }
}

void MissionRun::set_status(MissionStatus status) {
    const MissionStatus before = status_.exchange(status);
    if (before != status)
        log_.record(clock_.now(), "status_changed", {{"from", to_string(before)}, {"to", to_string(status)}});
}

MissionOutcome MissionRun::finish(MissionStatus status, std::string reason, int replans) {
    set_status(status);
    finish_recording(end_card(status, reason));
    keep_final_knowledge();
    std::size_t plan_count;
    {
        std::lock_guard lock(records_mutex_);
        plan_count = plans_.size();
    }
    log_.record(clock_.now(), "mission_finished",
                {{"status", to_string(status)},
                 {"reason", reason},
                 {"sim_duration", clock_.now()},
                 {"replans", replans},
                 {"plans", plan_count},
                 {"goals", ledger_.to_json()}});
    return {status, std::move(reason), clock_.now(), replans, ledger_.to_json()};
}

// No goal is pending any more: the outcome follows from what was achieved and dropped.
MissionOutcome MissionRun::settle(int replans) {
    if (!ledger_.any(GoalStatus::dropped))
        return finish(MissionStatus::succeeded, "every goal holds", replans);
    const std::string dropped = "dropped " + ledger_.dropped_summary();
    if (!ledger_.any(GoalStatus::achieved))
        return finish(MissionStatus::failed, "no goal could be achieved: " + dropped, replans);
    return finish(MissionStatus::partially_succeeded, "every goal still achievable holds; " + dropped,
                  replans);
}

MissionOutcome MissionRun::run(std::stop_token stop) {
    if (ran_.exchange(true)) throw std::logic_error("MissionRun::run called twice");
    std::stop_callback on_stop(stop, [&] {
        cancel_planner_ = true;
        pause_cv_.notify_all();
    });
    KnowledgeWriter writer(*kb_, log_, clock_);
    int next_id = 1;
    int replans = 0;
    std::string cause = "initial";
    set_status(MissionStatus::planning);
    measure_distances(writer);
    while (true) {
        if (stop.stop_requested()) return finish(MissionStatus::cancelled, "cancelled", replans);
        apply_timed_literals(writer);
        if (!goals_left(writer, stop)) return settle(replans);
        if (ledger_.only_deferred_pending()) wait_before_retry(writer, stop);
        std::vector<std::string> held;  // by text: the ledger may change before the plan ends
        for (std::size_t i : ledger_.held_by_order()) held.push_back(ledger_.goals()[i].text);
        PlanAttempt attempt = make_plan(cause, ledger_.plan_goals(), cancel_planner_);
        if (stop.stop_requested())
            return finish(MissionStatus::cancelled, "cancelled while planning", replans);
        if (const std::string why = forced_end(); !why.empty())
            return finish(MissionStatus::failed, why, replans);
        if (!attempt.plan) {
            if (!attempt.unsolvable)
                return finish(MissionStatus::failed, "no plan: " + attempt.failure, replans);
            // The goals kept plan together (each probe is a real plan); one
            // set that planned in no order is an answer the planner cannot give.
            if (oversubscribe(attempt.failure, cancel_planner_) == 0)
                return finish(MissionStatus::failed, "no plan: " + attempt.failure, replans);
            publish_goals();
            cause = "goals dropped: " + attempt.failure;
            continue;  // plans for the goals left, or settles
        }
        set_status(MissionStatus::executing);
        const Execution e = execute(attempt, writer, stop, next_id);
        if (e.end == Execution::End::cancelled) return finish(MissionStatus::cancelled, e.reason, replans);
        if (const std::string why = forced_end(); !why.empty())
            return finish(MissionStatus::failed, why, replans);
        count_failure(attempt, e);
        if (!goals_left(writer, stop)) return settle(replans);
        if (e.end == Execution::End::goals_reached)
            if (std::string next = release_held(held); !next.empty()) {
                // The plan did its part of the mission's order: the next plan
                // is for the goals it held back, which is no re-plan.
                cause = next;
                continue;
            }
        const std::string why = e.end == Execution::End::failed ? e.reason
                                : e.end == Execution::End::goals_reached
                                    ? "goals left out of the plan are still open"
                                    : "the plan was carried out but goals are still open";
        if (spec_.replan_strategy == ReplanStrategy::none) return finish(MissionStatus::failed, why, replans);
        if (replans >= spec_.max_replans)
            return finish(MissionStatus::failed,
                          "re-plan limit of " + std::to_string(spec_.max_replans) + " reached; last: " + why,
                          replans);
        ++replans;
        cause = why;
        set_status(MissionStatus::replanning);
        log_.record(clock_.now(), "replan", {{"cause", why}, {"replan", replans}});
    }
}

std::string MissionRun::release_held(const std::vector<std::string>& held) {
    std::vector<std::string> still;
    for (std::size_t i : ledger_.held_by_order()) still.push_back(ledger_.goals()[i].text);
    std::vector<std::string> released;
    std::string words;
    for (const std::string& g : held)
        if (std::find(still.begin(), still.end(), g) == still.end()) {
            released.push_back(g);
            words += (words.empty() ? "" : " ") + g;
        }
    if (released.empty()) return "";
    log_.record(clock_.now(), "goals_released",
                {{"goals", released}, {"reason", "the goals before them are done"}});
    return "next in the mission's order: " + words;
}

std::string MissionRun::forced_end() const {
    if (max_events_ > 0 && log_.size() >= max_events_)
        return "the event log reached this server's limit of " + std::to_string(max_events_) +
               " events per mission";
    std::lock_guard lock(end_mutex_);
    return end_reason_;
}

bool MissionRun::end_failed(std::string reason) {
    std::lock_guard lock(end_mutex_);
    if (!end_reason_.empty()) return false;
    end_reason_ = std::move(reason);
    cancel_planner_ = true;  // a planner that may search for minutes is not waited for
    return true;
}

std::string mib_text(std::uint64_t bytes) {
    char mib[32];
    std::snprintf(mib, sizeof mib, "%g", static_cast<double>(bytes) / (1 << 20));
    return std::string(mib) + " MiB (" + std::to_string(bytes) + " bytes)";
}

bool MissionRun::artifacts_open(bool now) {
    if (artifacts_closed_) return false;
    if (artifact_quota_ == 0) return true;
    const auto wall = std::chrono::steady_clock::now();
    if (!now && wall - artifacts_measured_ < kArtifactMeasureEvery) return true;
    artifacts_measured_ = wall;
    const std::uint64_t used = folder_bytes(artifact_dir_);
    if (used < artifact_quota_) return true;
    artifacts_closed_ = true;
    finish_recording(std::nullopt);  // the video ends where it is, and still plays
    log_.record(
        clock_.now(), "artifact_quota_reached",
        {{"quota_bytes", artifact_quota_},
         {"used_bytes", used},
         {"message", "the mission's artifacts reached this server's quota of " + mib_text(artifact_quota_) +
                         " per mission: it writes no more video, snapshots or audio, and goes on"}});
    return false;
}

// Only goals whose action just failed are left: trying at once would meet
// the same world. The clock runs (physics, faults, sensing) for
// retry_delay_s first.
void MissionRun::wait_before_retry(KnowledgeWriter& writer, std::stop_token stop) {
    if (spec_.retry_delay_s <= 0) return;
    const double until = clock_.now() + spec_.retry_delay_s;
    log_.record(clock_.now(), "retry_wait", {{"seconds", spec_.retry_delay_s}, {"until", until}});
    const double step = simulated_ ? simulated_->control_period() : spec_.retry_delay_s;
    while (clock_.now() < until && !stop.stop_requested()) {
        wait_while_paused(stop);
        clock_.advance_to(std::min(until, clock_.now() + step));
        apply_timed_literals(writer);
        sync_world(writer);
        record_frame(nullptr);
    }
}

// The robot located, the goals reviewed: is any goal still pending?
bool MissionRun::goals_left(KnowledgeWriter& writer, std::stop_token stop) {
    locate_robot(writer, stop);
    review_goals();
    return !ledger_.pending().empty();
}

void MissionRun::count_failure(const PlanAttempt& attempt, const Execution& e) {
    if (e.failure && e.failure->step) {
        const PlanGraph graph(kb_->domain(), attempt.problem, *attempt.plan);
        ledger_.action_failed(graph, *e.failure->step, describe(*e.failure), clock_.now());
    }
    ledger_.plan_ended();
}

void MissionRun::publish_goals() {
    std::lock_guard lock(records_mutex_);
    goals_json_ = ledger_.to_json();
}

nlohmann::json MissionRun::goals() const {
    std::lock_guard lock(records_mutex_);
    return goals_json_;
}

void MissionRun::review_goals() {
    ledger_.update(kb_->goals(), kb_->goals_open(), clock_.now());
    std::vector<std::size_t> check = ledger_.pending();
    const std::vector<std::size_t> dropped = ledger_.unreachable();
    check.insert(check.end(), dropped.begin(), dropped.end());
    if (!check.empty()) {
        std::vector<pddl::Condition> goals;
        for (std::size_t i : check) goals.push_back(ledger_.goals()[i].goal);
        std::vector<bool> reachable;
        try {
            reachable = planner::relaxed_reachable(kb_->domain(), problem_for({}), goals);
        } catch (const std::exception&) {
            reachable.assign(goals.size(), true);  // the planner will say what it cannot handle
        }
        for (std::size_t k = 0; k < check.size(); ++k) {
            const GoalRecord& g = ledger_.goals()[check[k]];
            if (g.status == GoalStatus::dropped && reachable[k])
                ledger_.restore(check[k], "it can be reached again", clock_.now());
            else if (g.status == GoalStatus::pending && !reachable[k])
                ledger_.drop(check[k], why_unreachable(g), true, clock_.now());
        }
    }
    publish_goals();
}

std::string MissionRun::why_unreachable(const GoalRecord& goal) const {
    return explain_unreachable(goal, {*kb_, simulated_.get(), log_.events(), lost_robot_});
}

std::size_t MissionRun::oversubscribe(const std::string& failure, const std::atomic<bool>& cancel) {
    // Greedy, in the goals' own order: keep a goal when the planner finds a
    // plan for it with those kept so far. Each probe is a real plan, so what
    // is kept is achievable together; the plan itself is made by the loop.
    std::vector<pddl::Condition> kept;
    for (const GoalRecord& g : ledger_.goals())
        if (g.status == GoalStatus::achieved) kept.push_back(g.goal);
    std::size_t dropped = 0;
    for (std::size_t i : ledger_.pending()) {
        const GoalRecord& g = ledger_.goals()[i];
        std::vector<pddl::Condition> with = kept;
        with.push_back(g.goal);
        const planner::PlanResult probe = solve(problem_for(with), cancel);
        if (planner::is_solved(probe.status)) {
            kept = std::move(with);
            continue;
        }
        ledger_.drop(i,
                     "no plan achieves it" +
                         std::string(kept.empty() ? "" : " together with the goals kept") + " (" +
                         planner::to_string(probe.status) +
                         (probe.message.empty() ? "" : ": " + probe.message) + "); the whole set: " + failure,
                     probe.status == planner::PlanStatus::UnsolvableProven, clock_.now());
        ++dropped;
    }
    return dropped;
}

pddl::Problem MissionRun::problem_for(const std::vector<pddl::Condition>& goals) const {
    knowledge::GeneratorOptions generator;
    generator.now = clock_.now();
    generator.open_goals_only = false;
    pddl::Problem problem = knowledge::ProblemGenerator(*kb_).generate(generator);
    problem.goal = pddl::Condition{};
    problem.goal.children = goals;
    return problem;
}

planner::PlanResult MissionRun::solve(const pddl::Problem& problem, const std::atomic<bool>& cancel) const {
    if (spec_.planner_command) {
        planner::ExternalPlannerOptions options;
        options.command_template = *spec_.planner_command;
        options.time_limit_s = spec_.planner_time_limit_s;
        options.cancel = &cancel;
        return planner::solve_external(kb_->domain(), problem, pddl::to_pddl(kb_->domain()),
                                       pddl::to_pddl(problem), options);
    }
    planner::PlannerOptions options;
    options.time_limit_s = spec_.planner_time_limit_s;
    options.seed = spec_.seed;
    options.cancel = &cancel;
    return planner::solve(kb_->domain(), problem, options);
}

// Goals that hold already stay goals (GoalLedger::plan_goals), so that the
// plan must keep them: an undock at the start would otherwise leave a
// "docked" goal broken.
MissionRun::PlanAttempt MissionRun::make_plan(const std::string& cause,
                                              const std::vector<pddl::Condition>& goals,
                                              const std::atomic<bool>& cancel) {
    PlanAttempt out;
    out.problem = problem_for(goals);
    const std::string problem_text = pddl::to_pddl(out.problem);
    const planner::PlanResult result = solve(out.problem, cancel);

    std::size_t index;
    {
        std::lock_guard lock(records_mutex_);
        index = plans_.size();
    }
    const std::string stem = "plan_" + std::to_string(index);
    add_artifact("problem", "problem_" + std::to_string(index) + ".pddl", problem_text);
    nlohmann::json record = {{"index", index},
                             {"cause", cause},
                             {"sim_time", clock_.now()},
                             {"problem_pddl", problem_text},
                             {"status", planner::to_string(result.status)},
                             {"message", result.message},
                             {"statistics", to_json(result.stats)}};
    if (planner::is_solved(result.status) && result.plan) {
        const PlanGraph graph(kb_->domain(), out.problem, *result.plan);
        const std::string plan_text = plan::to_text(*result.plan);
        record["plan_text"] = plan_text;
        record["makespan"] = result.makespan;
        record["graph"] = graph.to_json();
        add_artifact("plan", stem + ".txt", plan_text);
        add_artifact("plan_graph", stem + ".dot", graph.to_dot());
        log_.record(clock_.now(), "plan_found",
                    {{"index", index},
                     {"cause", cause},
                     {"makespan", result.makespan},
                     {"steps", result.plan->steps.size()},
                     {"plan", plan_text}});
        out.plan = *result.plan;
    } else {
        out.failure =
            planner::to_string(result.status) + (result.message.empty() ? "" : ": " + result.message);
        out.unsolvable = result.status == planner::PlanStatus::UnsolvableProven ||
                         result.status == planner::PlanStatus::UnsolvableIncompletely;
        log_.record(clock_.now(), "planning_failed",
                    {{"index", index},
                     {"cause", cause},
                     {"status", planner::to_string(result.status)},
                     {"message", result.message}});
    }
    std::lock_guard lock(records_mutex_);
    plans_.push_back(std::move(record));
    return out;
}

MissionRun::Execution MissionRun::execute(const PlanAttempt& attempt, KnowledgeWriter& writer,
                                          std::stop_token stop, int& next_id) {
    const plan::Plan& plan = *attempt.plan;
    const PlanGraph graph(kb_->domain(), attempt.problem, plan);
    DispatchOptions options;
    options.overrun_fraction = spec_.overrun_fraction;
    options.stall_s = spec_.stall_s;
    Dispatcher dispatcher(
        plan, graph, clock_.now(),
        [this](const std::string& op) -> ActionController& { return *controllers_.at(op); }, writer, log_,
        options, next_id);
    std::optional<std::uint64_t> validated_revision;
    while (true) {
        if (stop.stop_requested()) {
            dispatcher.cancel_all(clock_.now(), "mission cancelled");
            return {Execution::End::cancelled, "cancelled", std::nullopt};
        }
        const double now = clock_.now();
        apply_timed_literals(writer);
        sync_world(writer);
        if (const std::string why = forced_end(); !why.empty()) {
            dispatcher.cancel_all(now, why);
            return {Execution::End::failed, why, std::nullopt};
        }
        if (!relocalised_.empty()) {
            // The plan was made for a robot somewhere else: what runs is
            // stopped, and the next plan starts from where the sensor puts it.
            const std::string why = "kenny was moved (" + relocalised_ + "): re-planning from where he is";
            relocalised_.clear();
            dispatcher.cancel_all(now, why);
            return {Execution::End::failed, why, std::nullopt};
        }
        dispatcher.step(now);
        if (!dispatcher.running() && kb_->query_state(std::vector{attempt.problem.goal}).all_true) {
            record_frame(&dispatcher);  // the video runs to the instant the last goal came true
            return {Execution::End::goals_reached, "", std::nullopt};
        }
        std::vector<std::size_t> ready = dispatcher.ready(now);
        if (!ready.empty() && spec_.replan_strategy == ReplanStrategy::validate &&
            kb_->revision() != validated_revision) {
            if (!plan_still_valid(dispatcher, writer, attempt.problem.goal)) ready.clear();
            validated_revision = kb_->revision();
        }
        for (std::size_t step : ready) {
            if (dispatcher.failure()) break;
            dispatcher.dispatch(step, now);
        }
        record_frame(&dispatcher);
        if (dispatcher.finished()) {
            if (const auto& f = dispatcher.failure()) return {Execution::End::failed, describe(*f), *f};
            return {Execution::End::plan_done, "", std::nullopt};
        }
        const double next = std::min({dispatcher.next_time(now), next_timed_literal(), next_world_change()});
        if (next == kNever)
            return {Execution::End::failed, "the plan is stuck: nothing left can happen", std::nullopt};
        // A pause holds the clock where it is: the step in progress ends, no time passes.
        wait_while_paused(stop);
        if (recording_ && artifacts_open()) recording_->hold_until(next);
        clock_.advance_to(std::max(next, now));
    }
}

bool MissionRun::plan_still_valid(Dispatcher& dispatcher, KnowledgeWriter& writer,
                                  const pddl::Condition& goal) {
    const double now = clock_.now();
    const validation::ValidationResult v =
        validate_rest(writer, now, dispatcher.remaining_steps(), dispatcher.pending_ends(), goal);
    if (v.valid) return true;
    nlohmann::json data = {{"reason", v.reason}};
    if (!v.action.empty()) data["action"] = v.action;
    if (!v.condition.empty()) data["condition"] = v.condition;
    log_.record(now, "plan_invalid", data);
    dispatcher.abandon(v.reason);
    return false;
}

void MissionRun::apply_timed_literals(KnowledgeWriter& writer) {
    for (const pddl::TimedLiteral& til : kb_->timed_knowledge()) {
        if (til.time > clock_.now()) continue;
        writer.update(
            til.positive ? knowledge::Update::add_fact(til.atom) : knowledge::Update::remove_fact(til.atom),
            "timed literal at " + pddl::format_number(til.time));
        writer.update(knowledge::Update::remove_timed_literal(til), "timed literal happened");
    }
}

double MissionRun::next_timed_literal() const {
    double next = kNever;
    for (const pddl::TimedLiteral& til : kb_->timed_knowledge()) next = std::min(next, til.time);
    return next;
}

void MissionRun::wait_while_paused(std::stop_token stop) {
    std::unique_lock lock(pause_mutex_);
    pause_cv_.wait(lock, stop, [&] { return !paused_; });
}

void MissionRun::pause() {
    std::lock_guard lock(pause_mutex_);
    if (paused_ || is_final(status())) return;
    paused_ = true;
    log_.record(clock_.now(), "mission_paused");
}

void MissionRun::resume() {
    {
        std::lock_guard lock(pause_mutex_);
        if (!paused_) return;
        paused_ = false;
        log_.record(clock_.now(), "mission_resumed");
    }
    pause_cv_.notify_all();
}

sim::FaultSpec MissionRun::inject_fault(sim::FaultSpec fault) {
    if (!simulated_)
        throw SpecError("type", std::string(sim::to_string(fault.type)) + " needs a simulated world; " +
                                    world_.name + " has none");
    try {
        sim::check_fault(fault, simulated_->spec(), "");  // on the caller's thread, so the caller hears of it
    } catch (const sim::FieldError& e) {
        throw SpecError(e);
    }
    std::lock_guard lock(faults_mutex_);
    // Numbered on from the spec's own faults, so every fault of a mission has its own id.
    if (fault.id.empty()) fault.id = "fault" + std::to_string(spec_.faults.size() + ++faults_injected_);
    if (!fault.at) fault.at = clock_.now();  // "now" is this sim time, and the answer says which
    injected_.push_back(fault);
    return fault;
}

void MissionRun::sync_world(KnowledgeWriter& writer) {
    if (!simulated_) return;
    std::vector<sim::FaultSpec> injected;
    {
        std::lock_guard lock(faults_mutex_);
        injected.swap(injected_);
    }
    for (sim::FaultSpec& f : injected) {
        const std::string type(sim::to_string(f.type));
        try {
            simulated_->inject(f, "fault");
            // The whole fault, so a viewer can draw it from the event alone.
            nlohmann::json data = sim::to_json(f);
            data["at"] = f.at.value_or(0);
            log_.record(clock_.now(), "fault_injected", std::move(data));
        } catch (const SpecError& e) {
            log_.record(clock_.now(), "fault_rejected", {{"id", f.id}, {"type", type}, {"reason", e.what()}});
        }
    }
    simulated_->advance_to(clock_.now());
    bool cleared = false;
    for (const sim::SimEvent& e : simulated_->simulation().take_events()) {
        log_.record(e.time, "sim_" + e.type, {{"detail", e.detail}});
        cleared |= e.type == "fault_cleared";
        if (e.type == "kidnap_detected") relocalised_ = e.detail;
    }
    if (cleared) relearn_connections(writer);
    if (sensing_) sensing_->update(*simulated_, writer);
}

bool MissionRun::robot_located() const {
    if (!simulated_) return true;
    for (const SensingRule& rule : world_.sensing)
        if (kb_->propositions(rule.predicate, {simulated_->spec().robot_name}).empty()) return false;
    return true;
}

void MissionRun::locate_robot(KnowledgeWriter& writer, std::stop_token stop) {
    if (robot_located()) {
        lost_robot_.clear();
        return;
    }
    const sim::Pose2 at = simulated_->simulation().pose_estimate().pose;
    const std::vector<pddl::Name> objects = kb_->instances();
    std::vector<const sim::WaypointSpec*> nearest;
    for (const sim::WaypointSpec& w : simulated_->spec().waypoints)
        if (std::find(objects.begin(), objects.end(), w.name) != objects.end()) nearest.push_back(&w);
    // Nearest first as the crow flies; the drive finds whether the map gets there.
    std::sort(nearest.begin(), nearest.end(), [&](const sim::WaypointSpec* a, const sim::WaypointSpec* b) {
        return std::hypot(a->pose.x - at.x, a->pose.y - at.y) <
               std::hypot(b->pose.x - at.x, b->pose.y - at.y);
    });
    std::string tried;
    for (std::size_t k = 0; k < nearest.size() && k < 3 && !stop.stop_requested(); ++k) {
        const std::string failure = recovery_drive(nearest[k]->name, writer, stop);
        if (failure.empty()) {
            lost_robot_.clear();
            return;
        }
        tried += (tried.empty() ? "" : "; ") + nearest[k]->name + ": " + failure;
    }
    std::ostringstream why;
    why.precision(3);
    why << simulated_->spec().robot_name << " is at no waypoint and cannot reach one from (" << at.x << ", "
        << at.y << ")" << (tried.empty() ? "" : ": " + tried);
    for (const sim::ActiveFault& f : simulated_->simulation().active_faults())
        if (f.spec.type == sim::FaultType::motor)
            why << "; its " << f.spec.wheel << " wheel's motor is at " << f.spec.factor * 100 << " % (fault "
                << f.id << ")";
    lost_robot_ = why.str();
    log_.record(clock_.now(), "robot_lost", {{"reason", lost_robot_}});
}

// A drive outside any plan, as move_base's recovery behaviours are: to a
// waypoint, so that the knowledge base knows where the robot is. Returns
// why it failed, or "".
std::string MissionRun::recovery_drive(const std::string& waypoint, KnowledgeWriter& writer,
                                       std::stop_token stop) {
    sim::Simulation& sim = simulated_->simulation();
    const sim::Pose2 from = sim.pose_estimate().pose;
    log_.record(clock_.now(), "recovery_drive_started",
                {{"to", waypoint}, {"from", {from.x, from.y}}, {"reason", "the robot is at no waypoint"}});
    sim.navigate_to(waypoint);
    std::string failure = "cancelled";
    while (!stop.stop_requested()) {
        wait_while_paused(stop);
        clock_.advance_to(clock_.now() + simulated_->control_period());
        sync_world(writer);
        record_frame(nullptr);
        const sim::NavigationStatus& nav = sim.navigation();
        if (nav.state == sim::NavigationState::reached) {
            failure = robot_located() ? "" : "arrived, but the pose sensor does not place it there";
            break;
        }
        if (nav.state != sim::NavigationState::running) {
            failure = "navigation " + std::string(sim::to_string(nav.state)) + ": " + nav.reason;
            break;
        }
        if (clock_.now() - nav.progress_at >= spec_.stall_s) {
            sim.cancel_navigation();
            failure = "no progress for " + pddl::format_number(spec_.stall_s) + " s";
            break;
        }
    }
    log_.record(clock_.now(), failure.empty() ? "recovery_drive_succeeded" : "recovery_drive_failed",
                failure.empty() ? nlohmann::json{{"to", waypoint}}
                                : nlohmann::json{{"to", waypoint}, {"reason", failure}});
    return failure;
}

// What a drive learned is shut (its "learned" deletes) and the map now joins again comes back.
void MissionRun::relearn_connections(KnowledgeWriter& writer) {
    const sim::WorldSpec& spec = simulated_->spec();
    auto is_waypoint = [&](const pddl::Term& t) {
        return std::any_of(spec.waypoints.begin(), spec.waypoints.end(),
                           [&](const sim::WaypointSpec& w) { return w.name == t.name; });
    };
    std::set<std::string> seen;
    state::Changes reopened;
    for (const MissionEvent& e : log_.events()) {
        const std::string source = e.data.value("source", std::string());
        if (e.type != "fact_removed" || !source.ends_with(" learned")) continue;
        const std::string fact = e.data.value("fact", std::string());
        if (!seen.insert(fact).second) continue;
        pddl::Atom atom;
        try {
            atom = kb_->parse_fact(fact);
            if (kb_->query_state(std::vector<std::string>{fact}).all_true) continue;
        } catch (const knowledge::KnowledgeError&) {
            continue;  // it names an object the knowledge base no longer has
        }
        if (atom.args.size() != 2 || !is_waypoint(atom.args[0]) || !is_waypoint(atom.args[1])) continue;
        if (simulated_->simulation().distance(atom.args[0].name, atom.args[1].name))
            reopened.adds.push_back(atom);
    }
    writer.apply(reopened, "sensor map: a fault was cleared");
}

// The problem's travel distances are a model; a simulated world has the real
// ones. Every (distance a b) the knowledge base defines between two waypoints
// of the world becomes the length of the shortest free path on its map.
void MissionRun::measure_distances(KnowledgeWriter& writer) {
    if (!simulated_ || !kb_->domain().find_function("distance")) return;
    const sim::DistanceTable table = simulated_->simulation().distances();
    for (const pddl::FluentValue& f : kb_->function_values("distance")) {
        if (f.head.args.size() != 2) continue;
        const auto a = std::find(table.waypoints.begin(), table.waypoints.end(), f.head.args[0].name);
        const auto b = std::find(table.waypoints.begin(), table.waypoints.end(), f.head.args[1].name);
        if (a == table.waypoints.end() || b == table.waypoints.end()) continue;
        const auto& metres = table.metres[a - table.waypoints.begin()][b - table.waypoints.begin()];
        if (metres && std::abs(*metres - f.value) > 1e-3)
            writer.update(knowledge::Update::set_fluent(f.head, std::round(*metres * 1000) / 1000),
                          "sensor map");
    }
}

double MissionRun::next_world_change() const {
    if (!simulated_) return kNever;
    const sim::Simulation& sim = simulated_->simulation();
    // A fault due now is applied by the simulation's next step, so the clock
    // must move on by at least one.
    const auto due = sim.next_fault_at();
    return due ? std::max(*due, sim.time() + sim.step_size()) : kNever;
}

std::filesystem::path MissionRun::render_snapshot_now() {
    if (!recording_)
        throw std::runtime_error("this mission renders nothing: its spec asks for no video and no snapshots");
    std::future<std::filesystem::path> done;
    {
        // Under the lock that finish_recording() takes: a request is refused
        // here or failed there, never left waiting.
        std::lock_guard lock(snapshot_mutex_);
        if (is_final(status())) throw std::runtime_error("the mission has ended");
        if (artifacts_closed_)
            throw std::runtime_error("the mission reached this server's artifact quota of " +
                                     mib_text(artifact_quota_) + " per mission: it writes no more snapshots");
        done = snapshot_requests_.emplace_back().get_future();
    }
    return done.get();
}

// A plan step's label for the timeline's bar, short enough to fit it: "-> wp2"
// for a drive, "notify wp3" for a notification, else the operator and its
// last argument.
std::string MissionRun::timeline_label(const std::string& action) const {
    std::istringstream words(action.substr(1, action.size() - 2));  // "(op a b)"
    std::vector<std::string> parts{std::istream_iterator<std::string>(words), {}};
    if (parts.empty()) return action;
    const std::string type = world_.controller_for(parts.front()).type;
    if (parts.size() == 1) return parts.front();
    if (type == "navigate") return "-> " + parts.back();
    if (type == "speak") return "notify " + parts.back();
    return parts.front() + " " + parts.back();
}

// `dispatcher`: the plan running, for the HUD's timeline; none during a recovery drive.
void MissionRun::record_frame(const Dispatcher* dispatcher) {
    if (!recording_ || !artifacts_open()) return;
    std::vector<render::TimelineItem> timeline;
    std::optional<CurrentAction> action;
    for (const Dispatcher::StepView& s :
         dispatcher ? dispatcher->steps() : std::vector<Dispatcher::StepView>{}) {
        render::TimelineItem item{timeline_label(s.action),     s.start,         s.end,
                                  render::ActionState::pending, s.planned_start, s.planned_end};
        if (s.outcome == ActionInterface::Outcome::running) {
            item.state = render::ActionState::running;
            action = CurrentAction{s.action, s.start, s.end};
        } else if (s.outcome == ActionInterface::Outcome::achieved) {
            item.state = render::ActionState::done;
        } else if (s.outcome) {
            item.state = render::ActionState::failed;
        }
        timeline.push_back(std::move(item));
    }
    recording_->set_timeline(std::move(timeline), std::move(action));
    const sim::WorldSnapshot world = simulated_->simulation().snapshot();
    const std::vector<sim::ActiveFault>& faults = simulated_->simulation().active_faults();
    recording_->observe(world, faults);
    std::vector<std::promise<std::filesystem::path>> requests;
    {
        std::lock_guard lock(snapshot_mutex_);
        requests.swap(snapshot_requests_);
    }
    for (auto& request : requests) {
        const render::SnapshotRecord shot = recording_->snapshot(world, faults);
        {
            std::lock_guard lock(records_mutex_);
            artifacts_.push_back({"snapshot", shot.path, shot.sim_time});
        }
        request.set_value(shot.path);
    }
}

render::EndCard MissionRun::end_card(MissionStatus status, const std::string& reason) const {
    render::EndCard card;
    card.status = to_string(status);
    card.reason = reason;
    card.sim_duration = clock_.now();
    for (const GoalRecord& g : ledger_.goals()) {
        if (g.status == GoalStatus::achieved) card.achieved.push_back(g.text);
        if (g.status == GoalStatus::dropped) card.dropped.push_back({g.text, g.reason});
        if (g.status == GoalStatus::pending) card.open.push_back(g.text);
    }
    return card;
}

// At the mission's end (with its end card), or once its artifacts reach the
// quota (none: the mission goes on); once only.
void MissionRun::finish_recording(std::optional<render::EndCard> card) {
    if (!recording_ || recording_finished_) return;
    recording_finished_ = true;
    {
        std::lock_guard lock(snapshot_mutex_);
        const std::string why =
            artifacts_closed_ ? "the mission reached its artifact quota" : "the mission has ended";
        for (auto& request : snapshot_requests_)
            request.set_exception(std::make_exception_ptr(std::runtime_error(why)));
        snapshot_requests_.clear();
    }
    const render::RecordingSummary summary = recording_->finish(std::move(card));
    std::lock_guard lock(records_mutex_);
    for (const render::SnapshotRecord& s : summary.snapshots)
        if (std::none_of(artifacts_.begin(), artifacts_.end(),
                         [&](const Artifact& a) { return a.path == s.path; }))
            artifacts_.push_back({"snapshot", s.path, s.sim_time});
    if (!summary.video.empty()) artifacts_.push_back({"video", summary.video, clock_.now()});
}

// The knowledge base dies with the run; its last state, as PDDL (every goal
// of the mission as the problem's goal), stays readable after the end.
void MissionRun::keep_final_knowledge() {
    add_artifact("knowledge", kFinalDomain, pddl::to_pddl(kb_->domain()));
    add_artifact("knowledge", kFinalProblem, pddl::to_pddl(problem_for(kb_->goals())));
}

void MissionRun::add_artifact(std::string kind, const std::string& name, const std::string& content) {
    if (!artifacts_open(true)) return;  // the plan and its problem are in the store's plans all the same
    const std::filesystem::path path = artifact_dir_ / name;
    std::ofstream(path) << content;
    std::lock_guard lock(records_mutex_);
    artifacts_.push_back({std::move(kind), path, clock_.now()});
}

std::vector<Artifact> MissionRun::artifacts() const {
    std::lock_guard lock(records_mutex_);
    return artifacts_;
}

std::vector<nlohmann::json> MissionRun::plans() const {
    std::lock_guard lock(records_mutex_);
    return plans_;
}

}  // namespace plansim::mission
