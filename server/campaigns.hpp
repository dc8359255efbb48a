// The server's campaigns: a campaign spec posted is expanded (each mission
// checked as POST /missions would check it) and stored with its planned
// missions; a feeder thread submits them to the MissionManager as ordinary
// missions, keeping no more of them queued than there are workers, so the
// queue's back-pressure holds and other clients' missions still get in. At
// start, the campaigns a previous process left running go on: missions that
// finished are kept, those it interrupted are submitted again, and queued
// ones are the manager's own to resume. The report is built from the
// missions' records in the store, as campaign::build_report builds it from a
// campaign folder.
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "server/campaign/campaign_report.hpp"
#include "server/campaign/campaign_spec.hpp"
#include "server/mission_manager.hpp"
#include "server/store/mission_store.hpp"

namespace plansim::server {

class Campaigns {
public:
    // import_dir: the folder POST /campaigns/import may read under; empty: none.
    Campaigns(MissionStore& store, MissionManager& missions, std::filesystem::path import_dir = {});
    ~Campaigns();
    Campaigns(const Campaigns&) = delete;
    Campaigns& operator=(const Campaigns&) = delete;

    // Throws mission::SpecError naming the field as the campaign spec spells it.
    CampaignRecord submit(const nlohmann::json& body);
    // A finished campaign folder (a Slurm run's, campaign_folder.hpp) under
    // the import folder, kept as it is: status "imported", its missions'
    // records read once. Throws mission::SpecError("dir") for a folder that is
    // not one, outside the import folder, or when there is none.
    CampaignRecord import_folder(const std::string& dir);
    // The campaign and its progress: done/total, per status, ETA; null when unknown.
    std::optional<nlohmann::json> describe(const std::string& id) const;
    nlohmann::json list() const;
    enum class CancelResult { cancelled, already_finished, not_found };
    CancelResult cancel(const std::string& id);
    // campaign::build_report's JSON over the missions finished so far; null when unknown.
    std::optional<nlohmann::json> report(const std::string& id) const;
    // Stops the feeder (the manager's own shutdown stops the missions). Idempotent.
    void shutdown();

private:
    std::vector<campaign::MissionResult> results(const CampaignRecord& c,
                                                 const std::vector<CampaignMission>& ms) const;
    nlohmann::json describe(const CampaignRecord& c) const;
    void feed(std::stop_token stop);
    // Submits what the workers can take now; returns whether the campaign is over.
    bool feed_one(const std::string& id);

    MissionStore& store_;
    MissionManager& missions_;
    std::filesystem::path import_dir_;
    mutable std::mutex mutex_;  // guards started_
    // When this process began feeding each running campaign, and how many of its missions had ended then: the
    // ETA.
    struct Start {
        std::chrono::steady_clock::time_point at;
        std::size_t done = 0;
    };
    std::map<std::string, Start> started_;
    std::condition_variable_any wake_;
    std::jthread feeder_;  // last: stopped before what it uses
};

}  // namespace plansim::server
