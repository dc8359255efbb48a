// The campaign spec: strict (every error names its field as the spec writes
// it) and deterministic (the same spec gives the same missions, fault for
// fault; each variant meets the same faults on the same seed).
#include "server/campaign/campaign_spec.hpp"

#include <gtest/gtest.h>

#include <set>

namespace plansim::campaign {
namespace {

using nlohmann::json;

std::filesystem::path worlds() { return std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets/worlds"; }
const WorldLookup kLookup = [](const std::string& world) { return worlds() / world; };

json campus_campaign() {
    return json::parse(R"json({
      "name": "robustness", "seed": 7,
      "template": {"goals": ["(notified wp1)", "(notified wp2)"],
                   "faults": [{"type": "block_path", "corridor": "random", "at": {"uniform": [30, 300]},
                               "probability": 0.5},
                              {"type": "noise", "room": "random", "snr_db": {"uniform": [-10, 15]}},
                              {"type": "kidnap", "to": "random", "at": {"uniform": [10, 100]}, "probability": 0.3},
                              {"type": "motor", "wheel": "random", "factor": {"uniform": [0.3, 0.9]}}]},
      "seeds": {"from": 1, "count": 40},
      "variants": [{"name": "none", "patch": {"replan": {"strategy": "none"}}},
                   {"name": "alg1", "patch": {"replan": {"strategy": "on_failure"}}},
                   {"name": "alg2", "patch": {"replan": {"strategy": "validate"}}}]})json");
}

// The field a spec's error names; "" when it parses and expands.
std::string error_field(const json& body) {
    try {
        expand(parse_campaign_spec(body), kLookup);
    } catch (const mission::SpecError& e) {
        return e.field();
    }
    return "";
}

TEST(CampaignSpec, ErrorsNameTheField) {
    json c = campus_campaign();
    EXPECT_EQ(error_field(c), "");
    auto with = [&](const std::string& pointer, json value) {
        json d = c;
        d[json::json_pointer(pointer)] = std::move(value);
        return error_field(d);
    };
    auto without = [&](const std::string& key) {
        json d = c;
        d.erase(key);
        return error_field(d);
    };
    EXPECT_EQ(without("name"), "name");
    EXPECT_EQ(without("template"), "template");
    EXPECT_EQ(without("seeds"), "seeds");
    EXPECT_EQ(with("/bogus", 1), "bogus");
    EXPECT_EQ(with("/seeds", json::array({1, 2, 1})), "seeds[2]");
    EXPECT_EQ(with("/seeds", json::array({1, -2})), "seeds[1]");
    EXPECT_EQ(with("/seeds/count", 0), "seeds.count");
    EXPECT_EQ(with("/seeds/step", 2), "seeds.step");
    EXPECT_EQ(with("/template/seed", 3), "template.seed");
    EXPECT_EQ(with("/template/bogus", 3), "template.bogus");
    EXPECT_EQ(with("/template/world", "atlantis"), "template.world");
    EXPECT_EQ(with("/template/faults/0/at/uniform", json::array({300, 30})), "template.faults[0].at.uniform");
    EXPECT_EQ(with("/template/faults/0/probability", 1.5), "template.faults[0].probability");
    EXPECT_EQ(with("/template/faults/1/corridor", "random"), "template.faults[1].corridor");
    EXPECT_EQ(with("/template/faults/0/corridor", "atrium"), "template.faults[0].corridor");
    EXPECT_EQ(with("/template/faults/3/factor", 2), "template.faults[3].factor");
    EXPECT_EQ(with("/variants/1/name", "alg 1"), "variants[1].name");
    EXPECT_EQ(with("/variants/2/name", "alg1"), "variants[2].name");
    EXPECT_EQ(with("/variants/0/colour", "red"), "variants[0].colour");
    EXPECT_EQ(with("/variants/1/patch/replan/strategy", "pray"), "variants[1].patch.replan.strategy");
    EXPECT_EQ(with("/variants/1/patch/faults", json::array({{{"type", "close_door"}, {"door", "vault"}}})),
              "variants[1].patch.faults[0].door");
    EXPECT_EQ(with("/variants/1/patch/seed", 9), "variants[1].patch.seed");
    // The index is the fault's as written, even when an earlier one was drawn out.
    json d = c;
    d["template"]["faults"][0]["probability"] = 0;
    d["template"]["faults"][1]["snr_db"] = "loud";
    EXPECT_EQ(error_field(d), "template.faults[1].snr_db");
}

TEST(CampaignSpec, SeedsAsListOrRange) {
    json c = campus_campaign();
    c["seeds"] = json::array({5, 9});
    EXPECT_EQ(parse_campaign_spec(c).seeds, (std::vector<std::uint64_t>{5, 9}));
    c["seeds"] = {{"from", 10}, {"count", 3}};
    EXPECT_EQ(parse_campaign_spec(c).seeds, (std::vector<std::uint64_t>{10, 11, 12}));
    c.erase("variants");
    const auto missions = expand(parse_campaign_spec(c), kLookup);
    ASSERT_EQ(missions.size(), 4u);  // the baseline and three seeds
    EXPECT_EQ(missions[0].variant, "default");
}

TEST(CampaignSpec, SameSpecSameMissionsFaultForFault) {
    const auto a = expand(parse_campaign_spec(campus_campaign()), kLookup);
    const auto b = expand(parse_campaign_spec(campus_campaign()), kLookup);
    ASSERT_EQ(a.size(), 3u + 3 * 40);
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].id, b[i].id);
        EXPECT_EQ(a[i].spec, b[i].spec) << a[i].id;
    }
    // Another campaign seed draws other faults.
    json other = campus_campaign();
    other["seed"] = 8;
    const auto c = expand(parse_campaign_spec(other), kLookup);
    std::size_t differ = 0;
    for (std::size_t i = 3; i < a.size(); ++i) differ += a[i].spec["faults"] != c[i].spec["faults"];
    EXPECT_GT(differ, 100u);
}

TEST(CampaignSpec, DrawsFollowTheirDistributions) {
    const auto missions = expand(parse_campaign_spec(campus_campaign()), kLookup);
    std::set<std::string> corridors, rooms, wheels, kidnap_to;
    std::size_t blocks = 0, kidnaps = 0, n = 0;
    for (const PlannedMission& m : missions) {
        EXPECT_EQ(m.spec["render"]["video"], false) << "video is off unless a campaign asks";
        if (m.baseline) {
            EXPECT_TRUE(m.spec["faults"].empty()) << "the baseline is the fault-free run";
            EXPECT_EQ(m.seed, 1u);
            continue;
        }
        ++n;
        EXPECT_EQ(m.spec["seed"], m.seed);
        for (const json& f : m.spec["faults"]) {
            const std::string type = f["type"];
            if (type == "block_path") {
                ++blocks;
                corridors.insert(f["from"].get<std::string>() + "-" + f["to"].get<std::string>());
                EXPECT_GE(f["at"].get<double>(), 30);
                EXPECT_LE(f["at"].get<double>(), 300);
            } else if (type == "noise") {
                rooms.insert(f["room"]);
                EXPECT_GE(f["snr_db"].get<double>(), -10);
                EXPECT_LE(f["snr_db"].get<double>(), 15);
            } else if (type == "kidnap") {
                ++kidnaps;
                kidnap_to.insert(f["to"]);
            } else if (type == "motor") {
                wheels.insert(f["wheel"]);
                EXPECT_GE(f["factor"].get<double>(), 0.3);
                EXPECT_LE(f["factor"].get<double>(), 0.9);
            }
        }
    }
    EXPECT_EQ(n, 120u);
    // Probabilities 0.5 and 0.3 over 120 missions: far from 0 and from all.
    EXPECT_GT(blocks, 35u);
    EXPECT_LT(blocks, 85u);
    EXPECT_GT(kidnaps, 15u);
    EXPECT_LT(kidnaps, 60u);
    EXPECT_GE(corridors.size(), 4u);  // of the campus's six
    EXPECT_GE(rooms.size(), 4u);      // of five
    EXPECT_EQ(wheels.size(), 2u);
    EXPECT_GE(kidnap_to.size(), 4u);
}

// Common random numbers: on one seed, every variant meets the same faults.
TEST(CampaignSpec, VariantsMeetTheSameFaultsOnTheSameSeed) {
    const auto missions = expand(parse_campaign_spec(campus_campaign()), kLookup);
    for (std::size_t i = 3; i < 3 + 40; ++i) {
        const PlannedMission& none = missions[i];
        const PlannedMission& alg1 = missions[i + 40];
        const PlannedMission& alg2 = missions[i + 80];
        ASSERT_EQ(none.seed, alg1.seed);
        ASSERT_EQ(none.seed, alg2.seed);
        EXPECT_EQ(none.spec["faults"], alg1.spec["faults"]);
        EXPECT_EQ(none.spec["faults"], alg2.spec["faults"]);
        EXPECT_EQ(none.spec["replan"]["strategy"], "none");
        EXPECT_EQ(alg2.spec["replan"]["strategy"], "validate");
    }
}

}  // namespace
}  // namespace plansim::campaign
