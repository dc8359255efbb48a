// The MissionManager: every mission the server accepts, from submission to
// its end. A submitted spec is checked (SpecError naming the field; its PDDL
// and goals parsed against the world's model, which is parsed once per
// world), recorded (committed to the store before the caller answers), then
// waits in a bounded queue for one of a fixed pool of worker threads, which
// builds and runs its MissionRun (a spec the MissionRun still refuses ends
// as failed, with the reason).
// A queued mission is cancelled at once; a running one is asked to stop. Each
// mission is popped from the queue exactly once, under the lock that cancel
// also takes, so none runs twice and none is lost: at shutdown the running
// ones are stopped and recorded as interrupted, and the queued ones stay
// queued in the store, to run when the server starts again.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning/pddl/model.hpp"
#include "server/mission/mission_run.hpp"
#include "server/mission_reader.hpp"
#include "server/storage_keeper.hpp"
#include "server/store/event_batcher.hpp"
#include "server/store/mission_store.hpp"
#include "server/world_catalog.hpp"

namespace plansim::server {

struct ManagerOptions {
    std::size_t workers = 1;
    std::size_t queue_capacity = 64;  // missions waiting for a worker
    double max_planner_time_s = 60;   // a spec may not ask for more
    // planner.command runs a client's shell command line: off unless the
    // operator allows it.
    bool allow_planner_command = false;
    // Below this much free space on the data disk a new mission is refused
    // (its artifacts would not fit): the answer is 507.
    std::uint64_t min_free_disk_bytes = 256ull << 20;
    std::size_t max_events_per_mission =
        500000;  // beyond, the mission ends failed (MissionRun::limit_events)
    // While missions run: below this much free space they end failed, so
    // that the store still has room to record their end (0: no floor).
    std::uint64_t disk_floor_bytes = 64ull << 20;
    // A mission's own artifact files; beyond, it writes no more (MissionRun::limit_artifacts).
    std::uint64_t artifact_quota_mission_bytes = 1024ull << 20;
    StorageLimits storage;  // over finished missions (StorageKeeper)
};

// The data disk has less free space than ManagerOptions::min_free_disk_bytes.
class DiskFull : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The queue is full: come back after retry_after_s.
class QueueFull : public std::runtime_error {
public:
    explicit QueueFull(int retry_after_s)
        : std::runtime_error("the mission queue is full"), retry_after_s_(retry_after_s) {}
    int retry_after_s() const { return retry_after_s_; }

private:
    int retry_after_s_;
};

class MissionManager {
public:
    // Marks the missions a previous process left running as interrupted,
    // queues those it left queued, and starts the workers.
    MissionManager(MissionStore& store, const WorldCatalog& worlds, ManagerOptions options);
    ~MissionManager();
    MissionManager(const MissionManager&) = delete;
    MissionManager& operator=(const MissionManager&) = delete;

    // Throws mission::SpecError (the field at fault), mission::TextError (a
    // mission said in words that cannot be mapped), QueueFull or DiskFull.
    // wav: the mission spoken (its words replace the spec's text), the rest
    // of the spec from `spec`.
    MissionRecord submit(const nlohmann::json& spec, std::optional<std::string_view> wav = std::nullopt);
    // The spec submit() would run, checked, without running it; a mission
    // in words comes back as goals (POST /missions/parse).
    nlohmann::json parse(const nlohmann::json& spec, std::optional<std::string_view> wav = std::nullopt);

    enum class CancelResult { cancelled, stopping, already_finished, not_found };
    CancelResult cancel(const std::string& id);

    // The mission's run once a worker has started it, until it ends; null
    // otherwise. The pointer keeps it alive even after the mission ends.
    std::shared_ptr<mission::MissionRun> live(const std::string& id) const;

    // Blocks until some mission changes (an event, an end) after `generation`,
    // or `timeout` passes; returns the current generation. For event streams.
    std::uint64_t wait_for_change(std::uint64_t generation, std::chrono::milliseconds timeout) const;
    std::uint64_t generation() const;

    struct Load {
        std::size_t queued = 0, running = 0, workers = 0;
    };
    Load load() const;
    struct Disk {
        std::uint64_t total_bytes = 0, free_bytes = 0;  // of the data folder's file system
    };
    Disk disk() const;

    // Stops the workers: running missions end as interrupted. Idempotent.
    void shutdown();

    MissionStore& store() { return store_; }
    const WorldCatalog& worlds() const { return worlds_; }
    // Whether a queued or running mission is in `world` (an uploaded world
    // may not be removed then).
    bool uses_world(const std::string& world) const;
    // Forgets what was read of a world that was removed: its model and map.
    void forget_world(const std::string& world);

private:
    struct Job;
    class StoreSink;
    std::shared_ptr<Job> make_job(const std::string& id, const mission::MissionSpec& spec,
                                  std::shared_ptr<const WorldEntry> world);
    std::shared_ptr<const WorldEntry> world_of(const mission::MissionSpec& spec) const;
    // A world's PDDL, parsed once, to check the goals of specs against; null
    // when the world has none.
    std::shared_ptr<const pddl::Model> world_model(const WorldEntry& world);
    void check_model(const mission::MissionSpec& spec, const WorldEntry& world);
    mission::MissionSpec prepare(const nlohmann::json& body, std::optional<std::string_view> wav);
    mission::MissionSpec read_text(mission::MissionSpec spec, const WorldEntry& world,
                                   std::optional<std::string_view> wav);
    // The world's geometry, read once; null for a world without (symbolic).
    std::shared_ptr<const sim::WorldSpec> world_geometry(const WorldEntry& world);
    void check_world_fit(const mission::MissionSpec& spec, const WorldEntry& world);
    void work(std::stop_token stop);
    void run_job(Job& job);
    mission::MissionOutcome run_mission(Job& job);
    void ring();
    // The housekeeping thread: the disk floor every tick, the storage
    // limits after each mission's end and now and then (retention by age).
    void keep_house(std::stop_token stop);
    // Empty while the data disk has at least the floor free; else why a running mission must end.
    std::string below_disk_floor() const;
    std::string without_data_dir(std::string message) const;
    void end_running_missions(const std::string& reason);
    std::uint64_t running_artifact_bytes() const;

    MissionStore& store_;
    const WorldCatalog& worlds_;
    ManagerOptions options_;

    mutable std::mutex mutex_;  // guards jobs_, queue_, running_, stopping_
    std::condition_variable_any work_cv_;
    std::map<std::string, std::shared_ptr<Job>> jobs_;  // queued or running
    std::deque<std::shared_ptr<Job>> queue_;
    std::size_t running_ = 0;
    bool stopping_ = false;
    std::uint64_t ended_ = 0;  // missions ended (run, or cancelled while queued): wakes the housekeeping
    std::condition_variable_any house_cv_;

    std::mutex models_mutex_;
    std::map<std::string, std::shared_ptr<const pddl::Model>> models_;

    std::map<std::string, std::shared_ptr<const sim::WorldSpec>> geometries_;  // under models_mutex_
    MissionReader reader_;

    mutable std::mutex bell_mutex_;
    mutable std::condition_variable bell_cv_;
    std::uint64_t generation_ = 0;

    EventBatcher events_;
    StorageKeeper keeper_;
    std::vector<std::jthread> workers_;  // last: stopped before what they use
    std::jthread housekeeper_;
};

}  // namespace plansim::server
