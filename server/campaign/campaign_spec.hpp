// A campaign: one mission template run over many seeds in several variants
// (named JSON merge patches of the template: a re-plan strategy, a fault
// set, other goals), with faults that may be drawn at random per mission.
// Read strictly (an unknown or mistyped field is a SpecError naming it, e.g.
// "variants[1].patch.faults[0].at.uniform"), then expanded into concrete
// mission specs. Every draw comes from the campaign's seed, the mission's
// seed and the fault's place in the list, never from the variant: the same
// campaign spec gives the same missions fault for fault, and each variant
// meets the same faults on the same seed, so variants are compared on equal
// terms.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/mission/mission_spec.hpp"

namespace plansim::campaign {

struct Variant {
    std::string name;
    nlohmann::json patch = nlohmann::json::object();  // RFC 7386 merge patch of the template
};

struct CampaignSpec {
    std::string name;
    std::uint64_t seed = 1;  // the campaign's: every fault draw derives from it
    nlohmann::json mission_template = nlohmann::json::object();
    std::vector<std::uint64_t> seeds;  // one mission per seed and variant
    std::vector<Variant> variants;     // none given: one variant, "default", the template as it is
};

// Throws mission::SpecError naming the field.
CampaignSpec parse_campaign_spec(const nlohmann::json& body);
nlohmann::json to_json(const CampaignSpec& spec);

// One mission of a campaign, its spec concrete (no distribution left).
struct PlannedMission {
    std::string id;  // "v0-s17"; a baseline is "v0-baseline"
    std::string variant;
    std::uint64_t seed = 0;
    // The variant's fault-free run on the first seed: the reference for sim
    // durations ("how much longer does it take"); not counted as a mission.
    bool baseline = false;
    nlohmann::json spec;
};

// The world folder of a world name (the catalog's, or a command line's).
using WorldLookup = std::function<std::filesystem::path(const std::string& world)>;

// Every mission of the campaign, baselines first; each spec has passed
// mission::parse_mission_spec and the world check of its faults. Throws
// mission::SpecError with the field as the campaign spec names it.
std::vector<PlannedMission> expand(const CampaignSpec& spec, const WorldLookup& world_dir);

// A mission-spec field of variant `variant` as the campaign spec spells it:
// "variants[1].patch.replan.strategy" when the variant's patch sets it, else
// "template.replan.strategy".
std::string campaign_field(const CampaignSpec& spec, std::size_t variant, const std::string& mission_field);

nlohmann::json to_json(const PlannedMission& mission);
PlannedMission planned_mission_from_json(const nlohmann::json& j);

}  // namespace plansim::campaign
