#include "server/campaigns.hpp"

#include <ctime>

#include <spdlog/spdlog.h>

#include "server/campaign/campaign_folder.hpp"
#include "server/campaign/mission_folder.hpp"

namespace plansim::server {
namespace {

using nlohmann::json;

constexpr auto kFeedEvery = std::chrono::milliseconds(250);

// Seconds between two of the store's ISO-8601 UTC stamps ("2026-12-12T14:03:07.123Z"); 0 if either is unset.
double seconds_between(const std::string& from, const std::string& to) {
    auto seconds = [](const std::string& s) {
        std::tm t{};
        double sec = 0;
        if (std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%lf", &t.tm_year, &t.tm_mon, &t.tm_mday, &t.tm_hour,
                        &t.tm_min, &sec) != 6)
            return -1.0;
        t.tm_year -= 1900;
        t.tm_mon -= 1;
        return static_cast<double>(timegm(&t)) + sec;
    };
    const double a = seconds(from), b = seconds(to);
    return a < 0 || b < 0 ? 0.0 : b - a;
}

bool ended(const CampaignMission& m) {
    return !m.record.is_null() || (!m.mission.empty() && is_final_status(m.status));
}

}  // namespace

Campaigns::Campaigns(MissionStore& store, MissionManager& missions, std::filesystem::path import_dir)
    : store_(store), missions_(missions), import_dir_(std::move(import_dir)) {
    for (const CampaignRecord& c : store_.campaigns()) {
        if (c.status != "running") continue;
        std::size_t again = 0;
        for (const CampaignMission& m : store_.campaign_missions(c.id))
            if (m.status == "interrupted") {
                store_.assign_campaign_mission(c.id, m.key, "");
                ++again;
            }
        spdlog::info("campaign {}: resumed, {} interrupted mission(s) to run again", c.id, again);
    }
    feeder_ = std::jthread([this](std::stop_token stop) { feed(stop); });
}

Campaigns::~Campaigns() { shutdown(); }

void Campaigns::shutdown() {
    feeder_.request_stop();
    if (feeder_.joinable()) feeder_.join();
}

CampaignRecord Campaigns::submit(const nlohmann::json& body) {
    const campaign::CampaignSpec spec = campaign::parse_campaign_spec(body);
    const campaign::WorldLookup lookup = [&](const std::string& world) {
        const auto entry = missions_.worlds().find(world);
        if (!entry) throw mission::SpecError("world", "unknown world '" + world + "'");
        return entry->folder;
    };
    const std::vector<campaign::PlannedMission> planned = campaign::expand(spec, lookup);
    // The server's own checks (limits, PDDL against the world), once per
    // variant: seeds change only the draws, which expand() has checked.
    for (std::size_t v = 0; v < spec.variants.size(); ++v) try {
            for (const campaign::PlannedMission& m : planned)
                if (m.variant == spec.variants[v].name && !m.baseline) {
                    missions_.parse(m.spec);
                    break;
                }
        } catch (const mission::SpecError& e) {
            const std::string what = e.what();
            throw mission::SpecError(campaign::campaign_field(spec, v, e.field()),
                                     what.substr(std::min(what.size(), e.field().size() + 2)), e.where());
        }
    std::vector<std::pair<std::string, json>> rows;
    for (const campaign::PlannedMission& m : planned) rows.emplace_back(m.id, campaign::to_json(m));
    CampaignRecord record = store_.create_campaign(spec.name, campaign::to_json(spec), rows);
    {
        std::lock_guard lock(mutex_);
        started_[record.id] = {std::chrono::steady_clock::now(), 0};
    }
    wake_.notify_all();
    return record;
}

CampaignRecord Campaigns::import_folder(const std::string& dir) {
    if (import_dir_.empty())
        throw mission::SpecError(
            "dir", "this server imports no campaign folders (start it with --campaign-import-dir)");
    std::error_code ec;
    const std::filesystem::path root = std::filesystem::canonical(import_dir_, ec);
    const std::filesystem::path folder = std::filesystem::weakly_canonical(root / dir, ec);
    const auto [end, _] = std::mismatch(root.begin(), root.end(), folder.begin(), folder.end());
    if (ec || root.empty() || end != root.end())
        throw mission::SpecError("dir", "must be a folder under the server's campaign import folder");
    campaign::CampaignFolder read;
    try {
        read = campaign::read_campaign(folder);
    } catch (const std::exception&) {
        // The message would name the server's paths: say what is wanted instead.
        throw mission::SpecError("dir", "not a campaign folder (campaign.json, missions.json, missions/)");
    }
    std::vector<std::pair<std::string, json>> rows;
    std::vector<json> records;
    for (const campaign::MissionResult& m : read.missions) {
        rows.emplace_back(m.mission.id, campaign::to_json(m.mission));
        records.push_back(m.record ? *m.record : json());
    }
    return store_.create_campaign(read.spec.name, campaign::to_json(read.spec), rows, "imported", records);
}

void Campaigns::feed(std::stop_token stop) {
    while (!stop.stop_requested()) {
        for (const CampaignRecord& c : store_.campaigns()) {
            if (stop.stop_requested()) return;
            if (c.status != "running") continue;
            try {
                if (feed_one(c.id)) store_.set_campaign_status(c.id, "finished");
            } catch (const std::exception& e) {
                spdlog::error("campaign {}: {}", c.id, e.what());
            }
        }
        std::unique_lock lock(mutex_);
        wake_.wait_for(lock, stop, kFeedEvery, [] { return false; });
    }
}

bool Campaigns::feed_one(const std::string& id) {
    const std::vector<CampaignMission> ms = store_.campaign_missions(id);
    {
        std::lock_guard lock(mutex_);
        if (!started_.count(id)) {
            std::size_t done = 0;
            for (const CampaignMission& m : ms) done += ended(m);
            started_[id] = {std::chrono::steady_clock::now(), done};
        }
    }
    bool over = true;
    for (const CampaignMission& m : ms) {
        if (!m.mission.empty()) {
            over &= is_final_status(m.status);
            continue;
        }
        over = false;
        // Workers busy and as many waiting as there are workers: the rest wait
        // here, not in the queue, which stays open to other clients.
        const MissionManager::Load load = missions_.load();
        if (load.queued >= std::max<std::size_t>(1, load.workers)) break;
        try {
            const MissionRecord r = missions_.submit(m.planned.at("spec"));
            store_.assign_campaign_mission(id, m.key, r.id);
        } catch (const QueueFull&) {
            break;  // back-pressure: the next tick tries again
        } catch (const DiskFull& e) {
            spdlog::warn("campaign {}: {}", id, e.what());
            break;
        }
    }
    return over;
}

Campaigns::CancelResult Campaigns::cancel(const std::string& id) {
    const auto c = store_.campaign(id);
    if (!c) return CancelResult::not_found;
    if (c->status != "running") return CancelResult::already_finished;
    store_.set_campaign_status(id, "cancelled");  // first: the feeder submits no more
    for (const CampaignMission& m : store_.campaign_missions(id))
        if (!m.mission.empty() && !is_final_status(m.status)) missions_.cancel(m.mission);
    return CancelResult::cancelled;
}

json Campaigns::describe(const CampaignRecord& c) const {
    const std::vector<CampaignMission> ms = store_.campaign_missions(c.id);
    std::size_t total = 0, done = 0, all_done = 0;
    json statuses = json::object();
    for (const CampaignMission& m : ms) {
        all_done += ended(m);
        if (m.planned.value("baseline", false)) continue;
        ++total;
        done += ended(m);
        const std::string status = !m.record.is_null() ? m.record.value("status", "unknown")
                                   : m.mission.empty() ? "not_submitted"
                                                       : m.status;
        statuses[status] = statuses.value(status, 0) + 1;
    }
    json eta = nullptr;
    {
        std::lock_guard lock(mutex_);
        auto it = started_.find(c.id);
        if (c.status == "running" && it != started_.end() && all_done > it->second.done) {
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.at).count();
            eta = elapsed / (all_done - it->second.done) * (ms.size() - all_done);
        }
    }
    const std::string url = "/campaigns/" + c.id;
    return {{"id", c.id},
            {"url", url},
            {"name", c.name},
            {"status", c.status},
            {"created_at", c.created_at},
            {"finished_at", c.finished_at.empty() ? json(nullptr) : json(c.finished_at)},
            {"total", total},
            {"done", done},
            {"statuses", statuses},
            {"eta_s", eta},
            {"spec", c.spec},
            {"links",
             {{"self", url},
              {"missions", "/missions?campaign=" + c.id},
              {"cancel", url + "/cancel"},
              {"report", url + "/report"},
              {"report_html", url + "/report.html"}}}};
}

std::optional<json> Campaigns::describe(const std::string& id) const {
    const auto c = store_.campaign(id);
    if (!c) return std::nullopt;
    return describe(*c);
}

json Campaigns::list() const {
    json out = json::array();
    for (const CampaignRecord& c : store_.campaigns()) {
        json d = describe(c);
        d.erase("spec");
        out.push_back(std::move(d));
    }
    return out;
}

std::vector<campaign::MissionResult> Campaigns::results(const CampaignRecord&,
                                                        const std::vector<CampaignMission>& ms) const {
    std::vector<campaign::MissionResult> out;
    for (const CampaignMission& m : ms) {
        campaign::MissionResult r{campaign::planned_mission_from_json(m.planned), std::nullopt};
        if (!m.record.is_null())
            r.record = m.record;
        else if (ended(m))
            if (const auto record = store_.get(m.mission)) {
                mission::MissionOutcome outcome;
                outcome.status =
                    mission::parse_mission_status(record->status).value_or(mission::MissionStatus::failed);
                outcome.reason = record->reason;
                outcome.sim_duration = record->sim_duration;
                outcome.replans = record->replans;
                outcome.goals = record->goals;
                std::vector<mission::MissionEvent> replans;
                for (const StoredEvent& e : store_.events_of_type(m.mission, "replan"))
                    replans.push_back({e.seq, e.sim_time, e.wall_time, e.type, e.data});
                r.record = campaign::summarise(outcome, replans,
                                               seconds_between(record->started_at, record->finished_at));
            }
        out.push_back(std::move(r));
    }
    return out;
}

std::optional<json> Campaigns::report(const std::string& id) const {
    const auto c = store_.campaign(id);
    if (!c) return std::nullopt;
    const campaign::CampaignSpec spec = campaign::parse_campaign_spec(c->spec);
    const json wall =
        c->finished_at.empty() ? json(nullptr) : json(seconds_between(c->created_at, c->finished_at));
    json report = campaign::build_report(spec, results(*c, store_.campaign_missions(id)));
    report["wall_time_s"] = wall;
    report["id"] = id;
    return report;
}

}  // namespace plansim::server
