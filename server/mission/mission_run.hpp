// One mission: the closed loop of docs/architecture.md ("The loop, exactly") on the sim clock. The knowledge
// base is loaded from the world's (or the mission's own) domain and problem,
// the mission's goals are posted, a problem is generated and planned, the plan
// is dispatched, the controllers act, effects and sensed facts update the
// knowledge base, and the mission re-plans by its strategy until no goal is
// left pending, or it is cancelled. A goal no plan can reach any more, or
// one whose action failed max_attempts_per_goal times, is dropped with its
// cause (GoalLedger); the mission then ends succeeded (every goal holds),
// partially_succeeded (the rest hold) or failed (none could be achieved, or
// one still achievable was not: re-plan limit, planner time-out). Each
// mission has its own knowledge base and world.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning/knowledge/knowledge_base.hpp"
#include "planning/plan/plan.hpp"
#include "planning/planner/planner.hpp"
#include "render/frame_state.hpp"
#include "server/mission/action_controller.hpp"
#include "server/mission/events.hpp"
#include "server/mission/goal_ledger.hpp"
#include "server/mission/mission_spec.hpp"
#include "server/mission/plan_graph.hpp"
#include "server/mission/sim_clock.hpp"
#include "server/mission/world.hpp"

namespace plansim::mission {

struct SpeakOptions;

struct Artifact {
    std::string kind;  // video | snapshot | audio | problem | plan | plan_graph | transcript
    std::filesystem::path path;
    double sim_time = 0;
};

// The bytes of the files under `folder` (0 when it does not exist).
std::uint64_t folder_bytes(const std::filesystem::path& folder);
// "0.25 MiB (262144 bytes)": a limit as the flags give it, and exactly.
std::string mib_text(std::uint64_t bytes);

struct MissionOutcome {
    MissionStatus status = MissionStatus::failed;
    std::string reason;
    double sim_duration = 0;
    int replans = 0;
    nlohmann::json goals = nlohmann::json::array();  // GoalLedger::to_json()
};

class KnowledgeWriter;
class Dispatcher;
class SimulatedWorld;
class PoseSensing;
class MissionRecording;

class MissionRun {
public:
    // world_dir: the world's folder (assets/worlds/<name>/, holding world.json);
    // artifacts are written under artifact_dir (created if missing). Throws
    // SpecError for a spec that does not fit the world (a PDDL error in its
    // domain, problem or goals names the field and the line), WorldError for
    // a world file that cannot be used.
    MissionRun(MissionSpec spec, std::filesystem::path world_dir, std::filesystem::path artifact_dir,
               EventSink& sink);
    ~MissionRun();
    MissionRun(const MissionRun&) = delete;
    MissionRun& operator=(const MissionRun&) = delete;

    // A mission whose event log reaches `max` events ends failed, saying so:
    // a shared server keeps every event, and one runaway mission must not
    // fill its memory and disk. 0 (the default): no limit. Before run().
    void limit_events(std::size_t max) { max_events_ = max; }
    // Once the files under artifact_dir reach `max_bytes`, the mission writes
    // no more artifacts: the video is closed where it is (so it still plays),
    // an artifact_quota_reached event says so, and the mission goes on, its
    // outcome its own. 0 (the default): no limit. Before run().
    void limit_artifacts(std::uint64_t max_bytes) { artifact_quota_ = max_bytes; }
    // Thread-safe: the mission ends failed with `reason` at its next step (the
    // server's data disk is full, say). The first reason given stays: returns
    // whether this was it.
    bool end_failed(std::string reason);

    // Runs the mission to its end on the calling (worker) thread; once only.
    // A stop request cancels it (status cancelled) at the next step.
    MissionOutcome run(std::stop_token stop);

    // Thread-safe, also while run() is going.
    MissionStatus status() const { return status_.load(); }
    double sim_time() const { return clock_.now(); }
    // Applied at the next step (or at fault.at if that lies ahead). Throws
    // SpecError for a fault that does not fit (a symbolic world has none).
    sim::FaultSpec inject_fault(sim::FaultSpec fault);
    void pause();
    void resume();
    // The knowledge base is synchronised itself; updates posted through it
    // while the mission runs are exogenous changes (events with source
    // "exogenous"), which the validate strategy catches before the next dispatch.
    template <class F>
    decltype(auto) with_knowledge_base(F&& f) {
        return f(*kb_);
    }
    // The knowledge base's last state, written among the artifacts when the
    // mission ends (kind "knowledge"), so that it can be read afterwards.
    static constexpr const char* kFinalDomain = "final_domain.pddl";
    static constexpr const char* kFinalProblem = "final_problem.pddl";
    std::vector<Artifact> artifacts() const;
    // Every plan made: {index, cause, sim_time, problem_pddl, status, message,
    // plan_text, makespan, statistics, graph}.
    std::vector<nlohmann::json> plans() const;
    std::vector<MissionEvent> events() const { return log_.events(); }
    // The goals and what became of each, as MissionOutcome::goals.
    nlohmann::json goals() const;
    // A PNG of the state at the loop's next step, written before it returns.
    // Throws std::runtime_error when the mission renders nothing (its spec asks
    // for no video and no snapshots) or is not running.
    std::filesystem::path render_snapshot_now();

private:
    struct Execution;  // what executing one plan ended with
    struct PlanAttempt {
        std::optional<plan::Plan> plan;
        pddl::Problem problem;    // the problem it was made from
        std::string failure;      // why there is no plan
        bool unsolvable = false;  // proven, or the search space exhausted
    };

    void bind_controllers();
    void keep_final_knowledge();
    std::vector<std::pair<std::string, std::string>> ordered_goals(
        const std::vector<pddl::Condition>& goals) const;
    SpeakOptions speak_options(const nlohmann::json& options, const std::string& field) const;
    PlanAttempt make_plan(const std::string& cause, const std::vector<pddl::Condition>& goals,
                          const std::atomic<bool>& cancel);
    planner::PlanResult solve(const pddl::Problem& problem, const std::atomic<bool>& cancel) const;
    pddl::Problem problem_for(const std::vector<pddl::Condition>& goals) const;
    // Drops the pending goals no plan can reach and brings back dropped ones that can be again.
    void review_goals();
    // After the planner proved the goals unsolvable together: the largest
    // set it can plan for, found greedily; the others are dropped (returns
    // how many).
    std::size_t oversubscribe(const std::string& failure, const std::atomic<bool>& cancel);
    std::string why_unreachable(const GoalRecord& goal) const;
    // Before a plan: the knowledge base must know where the robot is. After
    // a drive that ended between waypoints it drives to the nearest one.
    void locate_robot(KnowledgeWriter& writer, std::stop_token stop);
    bool robot_located() const;
    std::string recovery_drive(const std::string& waypoint, KnowledgeWriter& writer, std::stop_token stop);
    // A cleared fault may open what a drive learned was shut: the map decides.
    void relearn_connections(KnowledgeWriter& writer);
    void count_failure(const PlanAttempt& attempt, const Execution& e);
    bool goals_left(KnowledgeWriter& writer, std::stop_token stop);
    void wait_before_retry(KnowledgeWriter& writer, std::stop_token stop);
    MissionOutcome settle(int replans);
    void publish_goals();
    // Logs the goals the order held back during the plan that ended and no
    // longer holds; returns the next plan's cause, or "" when none came free.
    std::string release_held(const std::vector<std::string>& held);
    Execution execute(const PlanAttempt& attempt, KnowledgeWriter& writer, std::stop_token stop,
                      int& next_id);
    bool plan_still_valid(Dispatcher& dispatcher, KnowledgeWriter& writer, const pddl::Condition& goal);
    void apply_timed_literals(KnowledgeWriter& writer);
    // Brings the simulated world to the clock's time and the knowledge base to what it senses.
    void sync_world(KnowledgeWriter& writer);
    double next_world_change() const;
    void measure_distances(KnowledgeWriter& writer);
    std::string timeline_label(const std::string& action) const;
    void record_frame(const Dispatcher* dispatcher);
    render::EndCard end_card(MissionStatus status, const std::string& reason) const;
    void finish_recording(std::optional<render::EndCard> card);
    double next_timed_literal() const;
    void wait_while_paused(std::stop_token stop);
    void set_status(MissionStatus status);
    MissionOutcome finish(MissionStatus status, std::string reason, int replans);
    void add_artifact(std::string kind, const std::string& name, const std::string& content);

    MissionSpec spec_;
    WorldModel world_;
    std::filesystem::path artifact_dir_;
    EventLog log_;
    SimClock clock_;
    std::unique_ptr<knowledge::KnowledgeBase> kb_;
    std::unique_ptr<SimulatedWorld> simulated_;  // none for a symbolic world
    std::unique_ptr<PoseSensing> sensing_;
    std::unique_ptr<MissionRecording> recording_;  // when the spec asks for video or snapshots
    bool recording_finished_ = false;              // loop thread only
    std::mutex snapshot_mutex_;
    std::vector<std::promise<std::filesystem::path>> snapshot_requests_;
    std::map<std::string, std::unique_ptr<ActionController>> controllers_;  // by operator
    std::atomic<MissionStatus> status_{MissionStatus::queued};
    std::atomic<bool> ran_{false};

    mutable std::mutex records_mutex_;  // guards plans_ and artifacts_
    std::vector<nlohmann::json> plans_;
    std::vector<Artifact> artifacts_;
    nlohmann::json goals_json_ = nlohmann::json::array();

    GoalLedger ledger_;        // loop thread only; published as goals_json_
    std::string lost_robot_;   // why the robot is at no waypoint, while it is
    std::string relocalised_;  // the pose sensor reported a jump (a kidnap) not yet acted on
    std::size_t max_events_ = 0;
    // Why the mission must end failed now, whatever its plan: the event
    // limit, or end_failed(); empty while it may go on.
    std::string forced_end() const;

    std::uint64_t artifact_quota_ = 0;
    std::atomic<bool> artifacts_closed_{false};  // the quota was reached
    std::chrono::steady_clock::time_point artifacts_measured_{};
    // Whether the mission may write another artifact; measures the folder
    // (at most every few hundred ms unless `now`) and closes it when full.
    bool artifacts_open(bool now = false);

    mutable std::mutex end_mutex_;
    std::string end_reason_;                   // from end_failed()
    std::atomic<bool> cancel_planner_{false};  // by a stop request or end_failed()

    std::mutex faults_mutex_;
    std::vector<sim::FaultSpec> injected_;  // posted by inject_fault, not yet applied
    std::size_t faults_injected_ = 0;

    std::mutex pause_mutex_;
    std::condition_variable_any pause_cv_;
    bool paused_ = false;
};

}  // namespace plansim::mission
