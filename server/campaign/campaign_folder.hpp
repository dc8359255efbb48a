// A campaign on disk, the one layout every backend shares (the local runner,
// Slurm's array tasks, the server's import):
//   DIR/campaign.json            the campaign spec, as parsed
//   DIR/missions.json            every planned mission (id, variant, seed, baseline, concrete spec)
//   DIR/missions/<id>/spec.json  the mission's spec, as plansim-run reads it
//   DIR/missions/<id>/...        what plansim-run writes (mission_folder.hpp); record.json once finished
//   DIR/report.json, report.html, plots/<name>.svg   the report
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <stop_token>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/campaign/campaign_report.hpp"
#include "server/campaign/campaign_spec.hpp"

namespace plansim::campaign {

// Writes campaign.json, missions.json and each mission's spec.json under dir.
void write_campaign(const std::filesystem::path& dir, const CampaignSpec& spec,
                    const std::vector<PlannedMission>& missions);

struct CampaignFolder {
    CampaignSpec spec;
    std::vector<MissionResult> missions;  // a record for each finished one
};
// Throws std::runtime_error naming the file that is missing or unreadable.
CampaignFolder read_campaign(const std::filesystem::path& dir);

// Writes report.json, report.html and plots/ from what has finished; returns the report.
nlohmann::json write_report(const std::filesystem::path& dir,
                            std::optional<double> wall_time_s = std::nullopt);

struct Progress {
    std::size_t done = 0, total = 0;
    double elapsed_s = 0;
    std::vector<std::pair<std::string, std::size_t>> succeeded;  // per variant, so far
    std::vector<std::pair<std::string, std::size_t>> finished;   // per variant, so far
};

// Runs the campaign's unfinished missions (those without a record.json; a
// folder re-run resumes) on `jobs` threads; `on_progress` is called after
// each mission ends, on the thread that ran it, one call at a time.
void run_local(const std::filesystem::path& dir, const WorldLookup& world_dir, std::size_t jobs,
               const std::function<void(const Progress&)>& on_progress, std::stop_token stop = {});

}  // namespace plansim::campaign
