#include "server/campaign/campaign_folder.hpp"

#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include "server/campaign/mission_folder.hpp"
#include "server/campaign/report_page.hpp"

namespace plansim::campaign {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json read_json(const fs::path& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read " + file.string());
    try {
        return json::parse(in);
    } catch (const json::exception& e) {
        throw std::runtime_error(file.string() + ": " + e.what());
    }
}

void write_text(const fs::path& file, const std::string& text) {
    const fs::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp);
        out << text;
        if (!out) throw std::runtime_error("cannot write " + tmp.string());
    }
    fs::rename(tmp, file);
}

}  // namespace

void write_campaign(const fs::path& dir, const CampaignSpec& spec,
                    const std::vector<PlannedMission>& missions) {
    fs::create_directories(dir / "missions");
    write_text(dir / "campaign.json", to_json(spec).dump(2) + "\n");
    json list = json::array();
    for (const PlannedMission& m : missions) {
        list.push_back(to_json(m));
        fs::create_directories(dir / "missions" / m.id);
        write_text(dir / "missions" / m.id / "spec.json", m.spec.dump(2) + "\n");
    }
    write_text(dir / "missions.json", list.dump() + "\n");
}

CampaignFolder read_campaign(const fs::path& dir) {
    CampaignFolder out;
    out.spec = parse_campaign_spec(read_json(dir / "campaign.json"));
    for (const json& m : read_json(dir / "missions.json")) {
        MissionResult r{planned_mission_from_json(m), std::nullopt};
        const fs::path record = dir / "missions" / r.mission.id / kRecordFile;
        if (fs::exists(record)) r.record = read_json(record);
        out.missions.push_back(std::move(r));
    }
    return out;
}

json write_report(const fs::path& dir, std::optional<double> wall_time_s) {
    const CampaignFolder folder = read_campaign(dir);
    const json report = build_report(folder.spec, folder.missions, wall_time_s);
    write_text(dir / "report.json", report.dump(2) + "\n");
    write_text(dir / "report.html", report_html(report));
    fs::create_directories(dir / "plots");
    for (const char* name : kPlotNames)
        write_text(dir / "plots" / (std::string(name) + ".svg"), plot_svg(report, name));
    return report;
}

void run_local(const fs::path& dir, const WorldLookup& world_dir, std::size_t jobs,
               const std::function<void(const Progress&)>& on_progress, std::stop_token stop) {
    const CampaignFolder folder = read_campaign(dir);
    std::vector<const MissionResult*> todo;
    Progress progress;
    for (const Variant& v : folder.spec.variants) {
        progress.succeeded.emplace_back(v.name, 0);
        progress.finished.emplace_back(v.name, 0);
    }
    auto count = [&](const PlannedMission& m, const json& record) {
        if (m.baseline) return;
        ++progress.done;
        for (std::size_t i = 0; i < progress.finished.size(); ++i)
            if (progress.finished[i].first == m.variant) {
                ++progress.finished[i].second;
                progress.succeeded[i].second += record.value("status", "") == "succeeded";
            }
    };
    for (const MissionResult& m : folder.missions) {
        progress.total += !m.mission.baseline;
        if (m.record)
            count(m.mission, *m.record);
        else
            todo.push_back(&m);
    }
    const auto started = std::chrono::steady_clock::now();
    std::mutex mutex;
    std::size_t next = 0;
    auto worker = [&] {
        for (;;) {
            const MissionResult* m;
            {
                std::lock_guard lock(mutex);
                if (next == todo.size() || stop.stop_requested()) return;
                m = todo[next++];
            }
            const mission::MissionSpec spec = mission::parse_mission_spec(m->mission.spec);
            json record;
            try {
                record = run_into_folder(spec, world_dir(spec.world), dir / "missions" / m->mission.id, stop);
            } catch (const std::exception& e) {
                // expand() checked every spec: what is left is the world changing meanwhile.
                record = {{"status", "failed"}, {"reason", std::string("not run: ") + e.what()}};
            }
            std::lock_guard lock(mutex);
            count(m->mission, record);
            progress.elapsed_s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            if (on_progress) on_progress(progress);
        }
    };
    std::vector<std::jthread> threads;
    for (std::size_t i = 0; i < std::max<std::size_t>(1, jobs); ++i) threads.emplace_back(worker);
}

}  // namespace plansim::campaign
