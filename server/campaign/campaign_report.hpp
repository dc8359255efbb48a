// A campaign's report: per variant, how its missions ended (succeeded,
// partially_succeeded, failed, each with its Wilson 95 % interval), the goals
// achieved per mission (mean, normal 95 % interval, histogram), re-plans per
// mission, sim duration relative to the variant's fault-free run (median and
// p90, nearest rank), wall time, and the causes of failure and of re-plans,
// ranked. Built from the missions' records alone (mission_folder.hpp's
// record.json, or the server's store), so a campaign run locally, on Slurm
// or by the server gives the same report from the same missions.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/campaign/campaign_spec.hpp"

namespace plansim::campaign {

struct MissionResult {
    PlannedMission mission;
    std::optional<nlohmann::json> record;  // summarise()'s; none while it has not finished
};

// A cause or reason with its numbers written as N: how causes are ranked
// ("action 3 ... failed" and "action 7 ... failed" are one cause).
std::string cause_class(const std::string& text);

// The Wilson score interval for k successes in n trials at z = 1.96.
std::pair<double, double> wilson_interval(std::size_t k, std::size_t n);

// `wall_time_s`: the campaign's own wall time when known (missions ran in
// parallel), else null.
nlohmann::json build_report(const CampaignSpec& campaign, const std::vector<MissionResult>& missions,
                            std::optional<double> wall_time_s = std::nullopt);

}  // namespace plansim::campaign
