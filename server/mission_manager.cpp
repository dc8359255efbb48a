#include "server/mission_manager.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>

#include <spdlog/spdlog.h>

#include "sim/world/world_spec.hpp"

namespace plansim::server {

// Each event goes to the store through the batcher; clients read events
// only from the store, so none is seen before it is committed.
class MissionManager::StoreSink : public mission::EventSink {
public:
    StoreSink(MissionManager& manager, std::string id) : manager_(manager), id_(std::move(id)) {}

    void on_event(const mission::MissionEvent& e) override {
        EventWrite w{id_, {e.seq, e.sim_time, e.wall_time, e.type, e.data}, std::nullopt};
        // The end is written by the worker, with the outcome's reason.
        if (e.type == "status_changed" && e.data.contains("to") && e.data["to"].is_string() &&
            !is_final_status(e.data["to"]))
            w.status = e.data["to"].get<std::string>();
        manager_.events_.add(std::move(w));
    }

private:
    MissionManager& manager_;
    std::string id_;
};

struct MissionManager::Job {
    std::string id;
    mission::MissionSpec spec;
    std::shared_ptr<const WorldEntry> world;   // held: an uploaded world may be removed meanwhile
    std::unique_ptr<StoreSink> sink;           // declared first: outlives the run
    std::unique_ptr<mission::MissionRun> run;  // built by the worker; guarded by mutex_
    std::stop_source stop;
    bool running = false;
    bool interrupted = false;  // stopped by shutdown, not by a client
};

MissionManager::MissionManager(MissionStore& store, const WorldCatalog& worlds, ManagerOptions options)
    : store_(store),
      worlds_(worlds),
      options_(options),
      events_(store, [this] { ring(); }),
      keeper_(store, options.storage) {
    int interrupted = store_.mark_unfinished_interrupted();
    if (interrupted > 0)
        spdlog::info("{} mission(s) left running by the last process marked interrupted", interrupted);
    for (const auto& record : store_.queued()) {
        try {
            mission::MissionSpec spec = mission::parse_mission_spec(record.spec);
            auto job = make_job(record.id, spec, world_of(spec));
            jobs_[record.id] = job;
            queue_.push_back(job);
        } catch (const std::exception& e) {
            store_.finish(record.id, "failed", std::string("cannot be resumed: ") + e.what(), 0, 0);
        }
    }
    if (!queue_.empty()) spdlog::info("{} queued mission(s) resumed", queue_.size());
    for (std::size_t i = 0; i < std::max<std::size_t>(1, options_.workers); ++i)
        workers_.emplace_back([this](std::stop_token stop) { work(stop); });
    housekeeper_ = std::jthread([this](std::stop_token stop) { keep_house(stop); });
}

MissionManager::~MissionManager() { shutdown(); }

std::shared_ptr<const WorldEntry> MissionManager::world_of(const mission::MissionSpec& spec) const {
    auto world = worlds_.find(spec.world);
    if (!world) {
        std::string known;
        for (const auto& w : worlds_.all()) known += (known.empty() ? "" : ", ") + w->name;
        throw mission::SpecError(
            "world", "unknown world '" + spec.world + "' (known: " + (known.empty() ? "none" : known) + ")");
    }
    return world;
}

std::shared_ptr<MissionManager::Job> MissionManager::make_job(const std::string& id,
                                                              const mission::MissionSpec& spec,
                                                              std::shared_ptr<const WorldEntry> world) {
    auto job = std::make_shared<Job>();
    job->id = id;
    job->spec = spec;
    job->world = std::move(world);
    job->sink = std::make_unique<StoreSink>(*this, id);
    return job;
}

bool MissionManager::uses_world(const std::string& world) const {
    std::lock_guard lock(mutex_);
    for (const auto& [id, job] : jobs_)
        if (job->world->name == world) return true;
    return false;
}

void MissionManager::forget_world(const std::string& world) {
    reader_.forget(world);
    std::lock_guard lock(models_mutex_);
    models_.erase(world);
    geometries_.erase(world);
}

std::shared_ptr<const pddl::Model> MissionManager::world_model(const WorldEntry& world) {
    std::lock_guard lock(models_mutex_);
    auto& model = models_[world.name];
    if (model) return model;
    mission::WorldModel w = mission::load_world(world.folder);
    if (!w.domain || !w.problem) return nullptr;
    // A world whose own PDDL is broken is the server's fault, not the
    // client's: its ModelError is no SpecError.
    return model = std::make_shared<const pddl::Model>(
               pddl::load_model_files(w.domain->string(), w.problem->string()));
}

// The PDDL a spec brings or names is checked now, so a client hears of a
// fault with its line and column at once; building the MissionRun (which
// checks the rest) is the worker's, off the request's path.
void MissionManager::check_model(const mission::MissionSpec& spec, const WorldEntry& world) {
    const bool own = spec.domain && spec.problem;
    std::shared_ptr<const pddl::Model> model = own ? nullptr : world_model(world);
    if (!own && !model)
        throw mission::SpecError(
            "domain",
            "world " + world.name + " has no PDDL model: the mission must bring a domain and a problem");
    try {
        if (own)
            pddl::load_model(*spec.domain, "domain", *spec.problem, "problem", spec.goals);
        else
            pddl::parse_goals(spec.goals, model->domain, model->problem);
    } catch (const pddl::ModelError& e) {
        throw mission::SpecError(e);
    }
}

std::shared_ptr<const sim::WorldSpec> MissionManager::world_geometry(const WorldEntry& world) {
    std::lock_guard lock(models_mutex_);
    auto [it, fresh] = geometries_.try_emplace(world.name);
    if (fresh && mission::load_world(world.folder).simulated)
        it->second = std::make_shared<sim::WorldSpec>(sim::load_world_spec(world.folder / "world.json"));
    return it->second;
}

// Faults and the camera name parts of the world: a name it lacks is the
// client's error now, not a mission that fails later.
void MissionManager::check_world_fit(const mission::MissionSpec& spec, const WorldEntry& world) {
    const std::shared_ptr<const sim::WorldSpec> geometry = world_geometry(world);
    if (!geometry) return;  // MissionRun refuses faults and rendering in a world without geometry
    for (std::size_t i = 0; i < spec.faults.size(); ++i) try {
            sim::check_fault(spec.faults[i], *geometry, "faults[" + std::to_string(i) + "]");
        } catch (const sim::FieldError& e) {
            throw mission::SpecError(e);
        }
    const std::string& camera = spec.render.camera;
    const auto& cameras = geometry->cameras;
    if (camera != "overview" && camera != "follow" &&
        std::none_of(cameras.begin(), cameras.end(), [&](const auto& c) { return c.name == camera; })) {
        std::string known = "overview, follow";
        for (const auto& c : cameras) known += ", " + c.name;
        throw mission::SpecError("render.camera", "world " + world.name + " has no camera " + camera +
                                                      " (its cameras: " + known + ")");
    }
}

// The spec a body asks for, checked whole; a mission said in text (or in
// `wav`, spoken) is read into its goals first.
mission::MissionSpec MissionManager::prepare(const nlohmann::json& body,
                                             std::optional<std::string_view> wav) {
    mission::MissionSpec spec = mission::parse_mission_spec(body);
    if (spec.planner_time_limit_s > options_.max_planner_time_s)
        throw mission::SpecError("planner.time_limit_s",
                                 "must be at most " + std::to_string(options_.max_planner_time_s));
    if (spec.planner_command && !options_.allow_planner_command)
        throw mission::SpecError("planner.command",
                                 "external planner commands are off on this server "
                                 "(start it with --allow-planner-command)");
    const std::shared_ptr<const WorldEntry> world = world_of(spec);
    if (wav || spec.text) spec = read_text(std::move(spec), *world, wav);
    check_model(spec, *world);
    check_world_fit(spec, *world);
    return spec;
}

mission::MissionSpec MissionManager::read_text(mission::MissionSpec spec, const WorldEntry& world,
                                               std::optional<std::string_view> wav) {
    if (wav && spec.text) throw mission::SpecError("text", "a spoken mission brings its words in the audio");
    if (!spec.goals.empty() || !spec.goal_order.empty() || !spec.message_minutes.empty())
        throw mission::SpecError("goals", "a spoken mission makes its own goals: give one or the other");
    std::shared_ptr<const pddl::Model> model;
    if (spec.domain) {
        try {
            model = std::make_shared<const pddl::Model>(
                pddl::load_model(*spec.domain, "domain", *spec.problem, "problem", {}));
        } catch (const pddl::ModelError& e) {
            throw mission::SpecError(e);
        }
    } else {
        model = world_model(world);
    }
    if (!model)
        throw mission::SpecError("text", "world " + world.name + " has no PDDL model to read a mission into");
    try {
        return wav ? reader_.hear(*wav, std::move(spec), world, *model)
                   : reader_.understand(std::move(spec), world, *model);
    } catch (const std::invalid_argument& e) {
        throw mission::SpecError("text", e.what());  // the world's words cannot make a vocabulary or grammar
    }
}

nlohmann::json MissionManager::parse(const nlohmann::json& body, std::optional<std::string_view> wav) {
    return mission::to_json(prepare(body, wav));
}

MissionRecord MissionManager::submit(const nlohmann::json& body, std::optional<std::string_view> wav) {
    const mission::MissionSpec spec = prepare(body, wav);
    const std::shared_ptr<const WorldEntry> world = world_of(spec);
    if (const Disk d = disk(); d.free_bytes < options_.min_free_disk_bytes)
        throw DiskFull("the data disk has " + std::to_string(d.free_bytes >> 20) +
                       " MiB free, less than the " + std::to_string(options_.min_free_disk_bytes >> 20) +
                       " MiB a mission needs");
    {
        std::lock_guard lock(mutex_);
        if (stopping_) throw QueueFull(5);
        if (queue_.size() >= options_.queue_capacity) throw QueueFull(2);
    }
    MissionRecord record = store_.create(world->name, mission::to_json(spec));
    std::shared_ptr<Job> job = make_job(record.id, spec, world);
    {
        std::lock_guard lock(mutex_);
        if (stopping_ || queue_.size() >= options_.queue_capacity) {
            store_.discard(record.id);
            throw QueueFull(stopping_ ? 5 : 2);
        }
        jobs_[record.id] = job;
        queue_.push_back(job);
    }
    work_cv_.notify_one();
    ring();
    return record;
}

MissionManager::CancelResult MissionManager::cancel(const std::string& id) {
    std::lock_guard lock(mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end()) {
        auto record = store_.get(id);
        if (!record) return CancelResult::not_found;
        return is_final_status(record->status) ? CancelResult::already_finished : CancelResult::stopping;
    }
    if (it->second->running) {
        it->second->stop.request_stop();
        return CancelResult::stopping;
    }
    std::erase(queue_, it->second);
    jobs_.erase(it);
    store_.finish(id, "cancelled", "cancelled before it started", 0, 0);
    ++ended_;
    house_cv_.notify_all();
    ring();
    return CancelResult::cancelled;
}

std::shared_ptr<mission::MissionRun> MissionManager::live(const std::string& id) const {
    std::lock_guard lock(mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end() || !it->second->run) return nullptr;
    // Shares the job's ownership, so the run's sink stays alive with it.
    return std::shared_ptr<mission::MissionRun>(it->second, it->second->run.get());
}

void MissionManager::work(std::stop_token stop) {
    // Missions run in the background: with every core busy running them, the
    // HTTP threads still answer at once (Linux nice is per thread).
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
    for (;;) {
        std::shared_ptr<Job> job;
        {
            std::unique_lock lock(mutex_);
            if (!work_cv_.wait(lock, stop, [&] { return stopping_ || !queue_.empty(); })) return;
            if (stopping_) return;
            job = queue_.front();
            queue_.pop_front();
            job->running = true;
            ++running_;
        }
        run_job(*job);
        {
            std::lock_guard lock(mutex_);
            jobs_.erase(job->id);
            --running_;
            ++ended_;
        }
        house_cv_.notify_all();
        ring();
    }
}

// Builds and runs the job's MissionRun; a spec it refuses, or a failure, is
// a failed outcome with the reason.
mission::MissionOutcome MissionManager::run_mission(Job& job) {
    // A mission that would start on a full disk would only fail there.
    if (std::string full = below_disk_floor(); !full.empty()) return {mission::MissionStatus::failed, full};
    try {
        auto run = std::make_unique<mission::MissionRun>(job.spec, job.world->folder,
                                                         store_.artifact_dir(job.id), *job.sink);
        run->limit_events(options_.max_events_per_mission);
        run->limit_artifacts(options_.artifact_quota_mission_bytes);
        {
            std::lock_guard lock(mutex_);
            job.run = std::move(run);
        }
        return job.run->run(job.stop.get_token());
    } catch (const std::exception& e) {
        // A write that failed first (ENOSPC before the housekeeping saw the floor) says why in words.
        const std::string full = below_disk_floor();
        const std::string what = without_data_dir(e.what());
        return {mission::MissionStatus::failed, full.empty() ? what : full + " (" + what + ")"};
    }
}

void MissionManager::run_job(Job& job) {
    spdlog::info("mission {}: started", job.id);
    mission::MissionOutcome outcome = run_mission(job);
    std::string status(mission::to_string(outcome.status));
    bool interrupted;
    {
        std::lock_guard lock(mutex_);
        interrupted = job.interrupted;
    }
    if (interrupted) {
        status = "interrupted";
        outcome.reason = "the server stopped before the mission finished";
    }
    events_.flush();  // the mission's events before its end
    try {
        const auto dir = store_.artifact_dir(job.id);
        if (job.run) {
            for (const auto& plan : job.run->plans()) store_.add_plan(job.id, plan);
            for (const auto& a : job.run->artifacts())
                store_.add_artifact(job.id, {a.kind, a.path.lexically_proximate(dir), a.sim_time});
        }
        store_.finish(job.id, status, outcome.reason, outcome.sim_duration, outcome.replans, outcome.goals);
    } catch (const std::exception& e) {
        spdlog::error("mission {}: end not stored: {}", job.id, e.what());
    }
    spdlog::info("mission {}: {} ({}) after {:.1f} s of sim time", job.id, status, outcome.reason,
                 outcome.sim_duration);
}

void MissionManager::ring() {
    {
        std::lock_guard lock(bell_mutex_);
        ++generation_;
    }
    bell_cv_.notify_all();
}

std::uint64_t MissionManager::generation() const {
    std::lock_guard lock(bell_mutex_);
    return generation_;
}

std::uint64_t MissionManager::wait_for_change(std::uint64_t seen, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(bell_mutex_);
    bell_cv_.wait_for(lock, timeout, [&] { return generation_ != seen; });
    return generation_;
}

MissionManager::Disk MissionManager::disk() const {
    std::error_code ec;
    const std::filesystem::space_info space = std::filesystem::space(store_.data_dir(), ec);
    if (ec) return {};
    return {space.capacity, space.available};
}

namespace {

constexpr auto kHouseTick = std::chrono::milliseconds(250);  // how soon a full disk is seen
constexpr auto kSweepEvery = std::chrono::seconds(60);       // retention by age needs no more

}  // namespace

void MissionManager::keep_house(std::stop_token stop) {
    std::uint64_t swept_at_ended = 0;
    auto last_sweep = std::chrono::steady_clock::now() - kSweepEvery;  // at start too
    while (!stop.stop_requested()) {
        bool ended;
        {
            std::unique_lock lock(mutex_);
            house_cv_.wait_for(lock, stop, kHouseTick, [&] { return ended_ != swept_at_ended; });
            ended = ended_ != swept_at_ended;
            swept_at_ended = ended_;
        }
        if (const std::string full = below_disk_floor(); !full.empty()) end_running_missions(full);
        if (!ended && std::chrono::steady_clock::now() - last_sweep < kSweepEvery) continue;
        last_sweep = std::chrono::steady_clock::now();
        try {
            keeper_.sweep(running_artifact_bytes());
        } catch (const std::exception& e) {
            spdlog::error("storage limits not applied: {}", e.what());
        }
    }
}

// A failed write's message names the file by its path; a mission's reason
// names it within the data folder, so no response shows the server's paths.
std::string MissionManager::without_data_dir(std::string message) const {
    for (const std::filesystem::path& dir :
         {std::filesystem::absolute(store_.data_dir()), store_.data_dir()}) {
        const std::string prefix = (dir / "").string();
        if (prefix.empty()) continue;
        for (std::size_t at; (at = message.find(prefix)) != std::string::npos;)
            message.erase(at, prefix.size());
    }
    return message;
}

std::string MissionManager::below_disk_floor() const {
    const Disk d = disk();
    if (options_.disk_floor_bytes == 0 || d.total_bytes == 0 || d.free_bytes >= options_.disk_floor_bytes)
        return "";
    return "the data disk is full: " + std::to_string(d.free_bytes >> 20) +
           " MiB free, below this server's floor of " + std::to_string(options_.disk_floor_bytes >> 20) +
           " MiB; the mission was stopped so that its record stays whole";
}

void MissionManager::end_running_missions(const std::string& reason) {
    std::lock_guard lock(mutex_);
    for (auto& [id, job] : jobs_)
        if (job->run && !is_final(job->run->status()) && job->run->end_failed(reason))
            spdlog::warn("mission {}: {}", id, reason);
}

std::uint64_t MissionManager::running_artifact_bytes() const {
    std::vector<std::string> running;
    {
        std::lock_guard lock(mutex_);
        for (const auto& [id, job] : jobs_)
            if (job->running) running.push_back(id);
    }
    std::uint64_t bytes = 0;
    for (const std::string& id : running) bytes += mission::folder_bytes(store_.artifact_dir(id));
    return bytes;
}

MissionManager::Load MissionManager::load() const {
    std::lock_guard lock(mutex_);
    return {queue_.size(), running_, workers_.size()};
}

void MissionManager::shutdown() {
    {
        std::lock_guard lock(mutex_);
        if (stopping_) return;
        stopping_ = true;
        for (auto& [id, job] : jobs_)
            if (job->running) {
                job->interrupted = true;
                job->stop.request_stop();
            }
    }
    work_cv_.notify_all();
    for (auto& w : workers_) w.join();
    workers_.clear();
    housekeeper_.request_stop();
    if (housekeeper_.joinable()) housekeeper_.join();
    ring();
}

}  // namespace plansim::server
