#include "server/campaign/mission_folder.hpp"

#include <chrono>
#include <fstream>
#include <map>
#include <mutex>

#include "server/mission/world.hpp"
#include "sim/faults/fault.hpp"
#include "sim/world/world_spec.hpp"

namespace plansim::campaign {
namespace {

using nlohmann::json;

// Every event as a JSON line, flushed per event: a killed run keeps what it did.
class JsonLinesSink : public mission::EventSink {
public:
    explicit JsonLinesSink(const std::filesystem::path& file) : out_(file) {
        if (!out_) throw std::runtime_error("cannot write " + file.string());
    }
    void on_event(const mission::MissionEvent& e) override {
        std::lock_guard lock(mutex_);
        out_ << mission::to_json(e).dump() << '\n';
        out_.flush();
    }

private:
    std::mutex mutex_;
    std::ofstream out_;
};

void write_file(const std::filesystem::path& file, const json& j) {
    const std::filesystem::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp);
        out << j.dump(2) << '\n';
        if (!out) throw std::runtime_error("cannot write " + tmp.string());
    }
    std::filesystem::rename(tmp, file);
}

}  // namespace

json summarise(const mission::MissionOutcome& outcome, const std::vector<mission::MissionEvent>& events,
               double wall_s) {
    std::map<std::string, int> causes;
    for (const mission::MissionEvent& e : events)
        if (e.type == "replan" && e.data.contains("cause") && e.data["cause"].is_string())
            ++causes[cause_class(e.data["cause"].get<std::string>())];
    int achieved = 0;
    for (const json& g : outcome.goals) achieved += g.value("status", "") == "achieved";
    return {{"status", mission::to_string(outcome.status)},
            {"reason", outcome.reason},
            {"sim_duration", outcome.sim_duration},
            {"replans", outcome.replans},
            {"goals", outcome.goals},
            {"goals_achieved", achieved},
            {"goals_total", outcome.goals.size()},
            {"replan_causes", causes},
            {"wall_s", wall_s}};
}

void check_faults_fit(const mission::MissionSpec& spec, const std::filesystem::path& world_dir) {
    if (spec.faults.empty() || !mission::load_world(world_dir).simulated) return;  // MissionRun refuses those
    const sim::WorldSpec world = sim::load_world_spec(world_dir / "world.json");
    for (std::size_t i = 0; i < spec.faults.size(); ++i) try {
            sim::check_fault(spec.faults[i], world, "faults[" + std::to_string(i) + "]");
        } catch (const sim::FieldError& e) {
            throw mission::SpecError(e);
        }
}

json run_into_folder(const mission::MissionSpec& spec, const std::filesystem::path& world_dir,
                     const std::filesystem::path& out, std::stop_token stop) {
    check_faults_fit(spec, world_dir);
    std::filesystem::create_directories(out);
    std::filesystem::remove(out / kRecordFile);
    const auto started = std::chrono::steady_clock::now();
    JsonLinesSink sink(out / "events.jsonl");
    mission::MissionRun run(spec, world_dir, out / "artifacts", sink);
    const mission::MissionOutcome outcome = run.run(stop);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    write_file(out / "plans.json", run.plans());
    json artifacts = json::array();
    for (const mission::Artifact& a : run.artifacts())
        artifacts.push_back(
            {{"kind", a.kind}, {"path", a.path.lexically_proximate(out).string()}, {"sim_time", a.sim_time}});
    write_file(out / "artifacts.json", artifacts);
    json record = summarise(outcome, run.events(), wall_s);
    record["seed"] = spec.seed;
    record["world"] = spec.world;
    write_file(out / kRecordFile, record);
    return record;
}

int exit_status(mission::MissionStatus status) {
    switch (status) {
        case mission::MissionStatus::succeeded: return 0;
        case mission::MissionStatus::partially_succeeded: return 4;
        default: return 1;
    }
}

}  // namespace plansim::campaign
