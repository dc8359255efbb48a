#include "server/campaign/campaign_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>

namespace plansim::campaign {
namespace {

using nlohmann::json;

constexpr double kZ = 1.96;  // 95 %

json rate(std::size_t k, std::size_t n) {
    const auto [lo, hi] = wilson_interval(k, n);
    return {{"count", k}, {"rate", n ? static_cast<double>(k) / n : 0.0}, {"ci95", json::array({lo, hi})}};
}

// Mean and its normal-approximation 95 % interval (t would be wider for tiny n; the report says "normal").
json mean_ci(const std::vector<double>& xs) {
    if (xs.empty()) return {{"mean", nullptr}, {"ci95", nullptr}};
    double sum = 0;
    for (double x : xs) sum += x;
    const double mean = sum / xs.size();
    double ss = 0;
    for (double x : xs) ss += (x - mean) * (x - mean);
    const double sd = xs.size() > 1 ? std::sqrt(ss / (xs.size() - 1)) : 0.0;
    const double half = kZ * sd / std::sqrt(static_cast<double>(xs.size()));
    return {{"mean", mean}, {"ci95", json::array({mean - half, mean + half})}};
}

// The nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double p) {
    const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * sorted.size()));
    return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

json ranked(const std::map<std::string, int>& counts) {
    std::vector<std::pair<std::string, int>> v(counts.begin(), counts.end());
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    json out = json::array();
    for (const auto& [cause, n] : v) out.push_back({{"cause", cause}, {"count", n}});
    return out;
}

json variant_report(const std::string& name, const std::vector<const MissionResult*>& ms,
                    const json* baseline) {
    std::size_t planned = ms.size(), ended = 0, succeeded = 0, partial = 0, failed = 0, stopped = 0;
    std::vector<double> goals, replans, relative, durations;
    std::map<int, int> goal_histogram;
    std::map<std::string, int> failure_causes, replan_causes;
    double wall = 0;
    const double base = baseline ? baseline->value("sim_duration", 0.0) : 0.0;
    for (const MissionResult* m : ms) {
        if (!m->record) continue;
        const json& r = *m->record;
        const std::string status = r.value("status", "");
        wall += r.value("wall_s", 0.0);
        if (status != "succeeded" && status != "partially_succeeded" && status != "failed") {
            ++stopped;  // cancelled or interrupted: no verdict on the mission
            continue;
        }
        ++ended;
        succeeded += status == "succeeded";
        partial += status == "partially_succeeded";
        failed += status == "failed";
        if (status != "succeeded") ++failure_causes[cause_class(r.value("reason", ""))];
        const int achieved = r.value("goals_achieved", 0);
        goals.push_back(achieved);
        ++goal_histogram[achieved];
        replans.push_back(r.value("replans", 0));
        const double d = r.value("sim_duration", 0.0);
        durations.push_back(d);
        if (base > 0) relative.push_back(d / base);
        const json causes = r.value("replan_causes", json::object());  // held: items() does not extend it
        for (const auto& [cause, n] : causes.items()) replan_causes[cause] += n.get<int>();
    }
    std::sort(relative.begin(), relative.end());
    std::sort(durations.begin(), durations.end());
    json histogram = json::array();
    for (const auto& [g, n] : goal_histogram) histogram.push_back({{"goals", g}, {"missions", n}});
    json duration = {{"baseline_s", baseline ? json(base) : json(nullptr)},
                     {"median_s", durations.empty() ? json(nullptr) : json(percentile(durations, 50))},
                     {"p90_s", durations.empty() ? json(nullptr) : json(percentile(durations, 90))},
                     {"median_relative", relative.empty() ? json(nullptr) : json(percentile(relative, 50))},
                     {"p90_relative", relative.empty() ? json(nullptr) : json(percentile(relative, 90))},
                     {"relative", relative}};
    json replan = mean_ci(replans);
    double total_replans = 0;
    for (double r : replans) total_replans += r;
    replan["total"] = total_replans;
    return {{"name", name},
            {"planned", planned},
            {"missions", ended},
            {"pending", planned - ended - stopped},
            {"stopped", stopped},
            {"succeeded", rate(succeeded, ended)},
            {"partially_succeeded", rate(partial, ended)},
            {"failed", rate(failed, ended)},
            {"goals_achieved", mean_ci(goals)},
            {"goals_histogram", histogram},
            {"replans", replan},
            {"sim_duration", duration},
            {"wall_s", {{"total", wall}, {"mean", ended + stopped ? wall / (ended + stopped) : 0.0}}},
            {"failure_causes", ranked(failure_causes)},
            {"replan_causes", ranked(replan_causes)}};
}

}  // namespace

std::string cause_class(const std::string& text) {
    static const std::regex number(R"(\d+(\.\d+)?)");
    return std::regex_replace(text, number, "N");
}

std::pair<double, double> wilson_interval(std::size_t k, std::size_t n) {
    if (n == 0) return {0, 1};
    const double p = static_cast<double>(k) / n, z2 = kZ * kZ, nn = static_cast<double>(n);
    const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
    const double half = kZ / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
    return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

nlohmann::json build_report(const CampaignSpec& campaign, const std::vector<MissionResult>& missions,
                            std::optional<double> wall_time_s) {
    json variants = json::array();
    std::size_t finished = 0, planned = 0;
    for (const Variant& v : campaign.variants) {
        std::vector<const MissionResult*> ms;
        const json* baseline = nullptr;
        for (const MissionResult& m : missions) {
            if (m.mission.variant != v.name) continue;
            if (m.mission.baseline) {
                if (m.record) baseline = &*m.record;
                continue;
            }
            ms.push_back(&m);
            finished += m.record.has_value();
        }
        planned += ms.size();
        variants.push_back(variant_report(v.name, ms, baseline));
    }
    return {
        {"campaign", campaign.name},
        {"seed", campaign.seed},
        {"missions", planned},
        {"finished", finished},
        {"wall_time_s", wall_time_s ? json(*wall_time_s) : json(nullptr)},
        {"intervals",
         "rates: Wilson score 95 %; means: normal approximation 95 %; sim duration: nearest-rank median and "
         "p90 of each mission's over its variant's fault-free run (first seed)"},
        {"variants", variants}};
}

}  // namespace plansim::campaign
