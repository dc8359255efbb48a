#include "server/campaign/campaign_spec.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <set>

#include "server/mission/world.hpp"
#include "sim/faults/fault.hpp"
#include "sim/json/object_reader.hpp"
#include "sim/random/seed.hpp"
#include "sim/world/world_spec.hpp"

namespace plansim::campaign {
namespace {

using mission::SpecError;
using nlohmann::json;

constexpr std::uint64_t kMaxMissions = 100000;

std::vector<std::uint64_t> read_seeds(const json* seeds) {
    if (!seeds) throw SpecError("seeds", "is required: a list of seeds or {\"from\": 1, \"count\": 50}");
    std::vector<std::uint64_t> out;
    if (seeds->is_object()) {
        sim::ObjectReader r(*seeds, "seeds");
        const std::uint64_t from = r.unsigned_integer("from").value_or(1);
        const auto count = r.integer("count", 1, kMaxMissions);
        if (!count) r.fail("count", "is required: how many seeds, from `from` on");
        r.finish();
        for (std::int64_t i = 0; i < *count; ++i) out.push_back(from + static_cast<std::uint64_t>(i));
        return out;
    }
    if (!seeds->is_array() || seeds->empty())
        throw SpecError("seeds", "must be a non-empty list of seeds or {\"from\": 1, \"count\": 50}");
    std::set<std::uint64_t> seen;
    for (std::size_t i = 0; i < seeds->size(); ++i) {
        const json& s = (*seeds)[i];
        const std::string field = "seeds[" + std::to_string(i) + "]";
        if (!s.is_number_unsigned() && !(s.is_number_integer() && s.get<std::int64_t>() >= 0))
            throw SpecError(field, "must be an unsigned integer");
        if (!seen.insert(s.get<std::uint64_t>()).second)
            throw SpecError(field, "repeats seed " + std::to_string(s.get<std::uint64_t>()));
        out.push_back(s.get<std::uint64_t>());
    }
    return out;
}

std::vector<Variant> read_variants(const json* variants) {
    if (!variants) return {Variant{"default", json::object()}};
    if (!variants->is_array() || variants->empty())
        throw SpecError("variants", "must be a non-empty list of {\"name\", \"patch\"}");
    std::vector<Variant> out;
    for (std::size_t i = 0; i < variants->size(); ++i) {
        const std::string field = "variants[" + std::to_string(i) + "]";
        sim::ObjectReader r((*variants)[i], field);
        Variant v{r.required_string("name"), json::object()};
        if (v.name.empty() || v.name.size() > 64 ||
            v.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") !=
                std::string::npos)
            r.fail("name", "must be 1 to 64 letters, digits, '_', '-' or '.'");
        for (const Variant& other : out)
            if (other.name == v.name) r.fail("name", "repeats variant " + v.name);
        if (const json* patch = r.find("patch")) {
            if (!patch->is_object()) r.fail("patch", "must be an object of mission-spec fields");
            if (patch->contains("seed"))
                throw SpecError(field + ".patch.seed", "is set by the campaign's seeds");
            v.patch = *patch;
        }
        r.finish();
        out.push_back(std::move(v));
    }
    return out;
}

// One draw in [0, 1) per (fault, field): derived, not sequential, so that
// adding a field or a fault never shifts another's draw.
double draw(std::uint64_t fault_seed, const std::string& field) {
    std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a of the field's name
    for (unsigned char c : field) h = (h ^ c) * 0x100000001b3ull;
    return static_cast<double>(sim::derive_seed(fault_seed, h) >> 11) * 0x1.0p-53;
}

// The world's names a "random" field picks from, by the fault's type.
std::vector<std::string> choices(const std::string& type, const std::string& key, const sim::WorldSpec& w,
                                 const std::string& field) {
    std::vector<std::string> out;
    if (key == "corridor" && type == "block_path")
        for (const auto& c : w.corridors) out.push_back(c.name);
    else if (key == "door" && type == "close_door")
        for (const auto& d : w.doors) out.push_back(d.name);
    else if (key == "room" && type == "noise")
        for (const auto& r : w.rooms) out.push_back(r.name);
    else if ((key == "to" && type == "kidnap") ||
             (key == "waypoint" && (type == "kidnap" || type == "noise")))
        for (const auto& p : w.waypoints) out.push_back(p.name);
    else if (key == "wheel" && type == "motor")
        out = {"left", "right"};
    else
        throw SpecError(field, "cannot be \"random\" in a " + type + " fault");
    if (out.empty()) throw SpecError(field, "is \"random\" but world " + w.name + " has none to choose from");
    return out;
}

double uniform(const json& value, double u, const std::string& field) {
    sim::ObjectReader r(value, field);
    const json* range = r.find("uniform");
    if (!range || !range->is_array() || range->size() != 2 || !(*range)[0].is_number() ||
        !(*range)[1].is_number() || (*range)[0].get<double>() > (*range)[1].get<double>())
        throw SpecError(field + ".uniform", "must be [low, high] with low <= high");
    r.finish();
    const double lo = (*range)[0].get<double>(), hi = (*range)[1].get<double>();
    return lo + u * (hi - lo);
}

// A fault with distributions made concrete, or null when its probability
// left it out of this mission.
json concrete_fault(const json& fault, std::uint64_t fault_seed, const sim::WorldSpec* world,
                    const std::string& field) {
    if (!fault.is_object()) throw SpecError(field, "must be a fault object");
    const std::string type = fault.contains("type") && fault["type"].is_string() ? fault["type"] : "";
    json out = json::object();
    for (const auto& [key, value] : fault.items()) {
        const std::string at = field + "." + key;
        const double u = draw(fault_seed, key);
        if (key == "probability") {
            if (!value.is_number() || value.get<double>() < 0 || value.get<double>() > 1)
                throw SpecError(at, "must be a number in [0, 1]");
            if (u >= value.get<double>()) return nullptr;
        } else if (value == "random") {
            if (!world)
                throw SpecError(at, "is \"random\" but the world is symbolic: it has nothing to draw");
            const std::vector<std::string> names = choices(type, key, *world, at);
            out[key] = names[std::min(names.size() - 1, static_cast<std::size_t>(u * names.size()))];
        } else if (value.is_object() && value.contains("uniform")) {
            out[key] = uniform(value, u, at);
        } else {
            out[key] = value;
        }
    }
    // A corridor by name stands for its two waypoints, as block_path takes it.
    if (out.contains("corridor")) {
        if (type != "block_path" || !out["corridor"].is_string() || !world)
            throw SpecError(field + ".corridor", "names a corridor of the world, in a block_path fault");
        const std::string name = out["corridor"];
        const auto& cs = world->corridors;
        auto c = std::find_if(cs.begin(), cs.end(), [&](const auto& x) { return x.name == name; });
        if (c == cs.end())
            throw SpecError(field + ".corridor", "world " + world->name + " has no corridor " + name);
        if (out.contains("from") || out.contains("to"))
            throw SpecError(field + ".corridor",
                            "names the corridor instead of from and to: give one or the other");
        out["from"] = c->from;
        out["to"] = c->to;
        out.erase("corridor");
    }
    return out;
}

// Where a mission-spec field came from: the variant's patch, else the template.
struct Origin {
    const CampaignSpec& campaign;
    std::size_t variant;
    std::vector<std::size_t> fault_index;  // concrete fault -> its place in the list written

    std::string of(const std::string& field) const {
        std::string rest = field;
        if (field.rfind("faults[", 0) == 0) {
            const std::size_t close = field.find(']');
            const std::size_t j = std::stoul(field.substr(7, close - 7));
            if (j < fault_index.size())
                rest = "faults[" + std::to_string(fault_index[j]) + "]" + field.substr(close + 1);
        }
        return campaign_field(campaign, variant, rest);
    }
};

class Expander {
public:
    Expander(const CampaignSpec& spec, const WorldLookup& lookup) : spec_(spec), lookup_(lookup) {}

    PlannedMission mission(std::size_t v, std::optional<std::uint64_t> seed) {
        const Variant& variant = spec_.variants[v];
        json merged = spec_.mission_template;
        merged.merge_patch(variant.patch);
        Origin origin{spec_, v, {}};
        PlannedMission out;
        out.variant = variant.name;
        out.baseline = !seed;
        out.seed = seed.value_or(spec_.seeds.front());
        out.id = "v" + std::to_string(v) + (seed ? "-s" + std::to_string(*seed) : "-baseline");
        // Pictures cost more than the mission; a campaign asks for them.
        if (!merged.contains("render") || !merged["render"].is_object() ||
            !merged["render"].contains("video"))
            merged["render"]["video"] = false;
        merged["seed"] = out.seed;
        try {
            const std::string world = merged.contains("world") && merged["world"].is_string()
                                          ? merged["world"].get<std::string>()
                                          : mission::MissionSpec{}.world;
            const sim::WorldSpec* geometry = world_geometry(world);  // throws for an unknown world
            if (!seed) {
                merged.erase("faults");
            } else if (merged.contains("faults")) {
                if (!merged["faults"].is_array())
                    throw SpecError("faults", "must be a list of fault objects");
                json faults = json::array();
                const std::uint64_t mission_seed = sim::derive_seed(spec_.seed, *seed);
                for (std::size_t k = 0; k < merged["faults"].size(); ++k) {
                    json f = concrete_fault(merged["faults"][k], sim::derive_seed(mission_seed, k + 1),
                                            geometry, "faults[" + std::to_string(k) + "]");
                    if (f.is_null()) continue;
                    faults.push_back(std::move(f));
                    origin.fault_index.push_back(k);
                }
                merged["faults"] = faults;
            }
            const mission::MissionSpec parsed = mission::parse_mission_spec(merged);
            if (geometry)
                for (std::size_t k = 0; k < parsed.faults.size(); ++k)
                    sim::check_fault(parsed.faults[k], *geometry, "faults[" + std::to_string(k) + "]");
            out.spec = mission::to_json(parsed);
        } catch (const SpecError& e) {
            throw SpecError(origin.of(e.field()), message_of(e), e.where());
        } catch (const sim::FieldError& e) {
            throw SpecError(origin.of(e.field()), e.message());
        }
        return out;
    }

private:
    static std::string message_of(const SpecError& e) {
        const std::string what = e.what();
        return what.substr(std::min(what.size(), e.field().size() + 2));
    }

    const sim::WorldSpec* world_geometry(const std::string& world) {
        if (world.empty() || world.find_first_of("/\\") != std::string::npos || world.front() == '.')
            throw SpecError("world", "must be the name of a world folder, not \"" + world + "\"");
        auto [it, fresh] = worlds_.try_emplace(world);
        if (fresh) {
            const std::filesystem::path dir = lookup_(world);
            if (!std::filesystem::exists(dir / "world.json"))
                throw SpecError("world", "unknown world '" + world + "'");
            if (mission::load_world(dir).simulated)
                it->second = std::make_unique<sim::WorldSpec>(sim::load_world_spec(dir / "world.json"));
        }
        return it->second.get();
    }

    const CampaignSpec& spec_;
    const WorldLookup& lookup_;
    std::map<std::string, std::unique_ptr<sim::WorldSpec>> worlds_;
};

}  // namespace

CampaignSpec parse_campaign_spec(const nlohmann::json& body) try {
    CampaignSpec spec;
    sim::ObjectReader r(body, "");
    spec.name = r.required_string("name");
    if (spec.name.empty() || spec.name.size() > 200) r.fail("name", "must be 1 to 200 characters");
    if (auto seed = r.unsigned_integer("seed")) spec.seed = *seed;
    const json* tmpl = r.find("template");
    if (!tmpl || !tmpl->is_object())
        throw SpecError("template", "is required: an object of mission-spec fields");
    if (tmpl->contains("seed")) throw SpecError("template.seed", "is set by the campaign's seeds");
    spec.mission_template = *tmpl;
    spec.seeds = read_seeds(r.find("seeds"));
    spec.variants = read_variants(r.find("variants"));
    r.finish();
    if (spec.seeds.size() * spec.variants.size() > kMaxMissions)
        throw SpecError("seeds",
                        "seeds times variants must be at most " + std::to_string(kMaxMissions) + " missions");
    return spec;
} catch (const sim::FieldError& e) {
    throw SpecError(e);
}

nlohmann::json to_json(const CampaignSpec& spec) {
    json variants = json::array();
    for (const Variant& v : spec.variants) variants.push_back({{"name", v.name}, {"patch", v.patch}});
    return {{"name", spec.name},
            {"seed", spec.seed},
            {"template", spec.mission_template},
            {"seeds", spec.seeds},
            {"variants", variants}};
}

std::vector<PlannedMission> expand(const CampaignSpec& spec, const WorldLookup& world_dir) {
    Expander expander(spec, world_dir);
    std::vector<PlannedMission> out;
    for (std::size_t v = 0; v < spec.variants.size(); ++v) out.push_back(expander.mission(v, std::nullopt));
    for (std::size_t v = 0; v < spec.variants.size(); ++v)
        for (std::uint64_t seed : spec.seeds) out.push_back(expander.mission(v, seed));
    return out;
}

std::string campaign_field(const CampaignSpec& spec, std::size_t variant, const std::string& field) {
    const std::string top = field.substr(0, field.find_first_of(".["));
    if (variant < spec.variants.size() && spec.variants[variant].patch.contains(top))
        return "variants[" + std::to_string(variant) + "].patch." + field;
    return "template." + field;
}

nlohmann::json to_json(const PlannedMission& m) {
    return {
        {"id", m.id}, {"variant", m.variant}, {"seed", m.seed}, {"baseline", m.baseline}, {"spec", m.spec}};
}

PlannedMission planned_mission_from_json(const nlohmann::json& j) {
    return {j.at("id").get<std::string>(), j.at("variant").get<std::string>(),
            j.at("seed").get<std::uint64_t>(), j.at("baseline").get<bool>(), j.at("spec")};
}

}  // namespace plansim::campaign
