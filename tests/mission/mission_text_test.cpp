// Missions from sentences on the campus: each sentence of the set is read into
// the goals, the order and the minutes written beside it, or refused naming
// the words at fault. The vocabulary comes from the real campus world file and
// its PDDL, as the server builds it.
#include "server/mission/mission_text.hpp"

#include <gtest/gtest.h>

#include <set>

#include "planning/pddl/model.hpp"
#include "server/mission/command_vocabulary.hpp"
#include "server/mission/world.hpp"
#include "server/mission/world_vocabulary.hpp"

namespace plansim::mission {
namespace {

const CommandVocabulary& campus() {
    static const CommandVocabulary v = [] {
        const WorldModel world =
            load_world(std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets/worlds/campus");
        const pddl::Model model = pddl::load_model_files(world.domain->string(), world.problem->string());
        return make_vocabulary(world, model.domain, model.problem);
    }();
    return v;
}

// Short names for the goals: n3 = (notified wp3), v0 = (visited wp0),
// gd = (robot_at kenny dock).
std::string goal(const std::string& s) {
    const std::string where = s.substr(1) == "d" ? "dock" : "wp" + s.substr(1);
    if (s[0] == 'n') return "(notified " + where + ")";
    if (s[0] == 'v') return "(visited " + where + ")";
    return "(robot_at kenny " + where + ")";
}

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::string word;
    for (char c : s + " ") {
        if (c == ' ') {
            if (!word.empty()) out.push_back(word);
            word.clear();
        } else {
            word += c;
        }
    }
    return out;
}

struct Understood {
    std::string text;
    std::string goals;    // "n1 n3 n5", in the order said
    std::string order;    // "n3<n1 n3<n2"
    std::string minutes;  // "1=15 3=15"
};

const std::vector<Understood> understood = {
    {"Remind rooms 1, 3 and 5 that the exam ends in 15 minutes.", "n1 n3 n5", "", "1=15 3=15 5=15"},
    {"Tell exam room 2 there are ten minutes left, then go back to the dock.", "n2 gd", "n2<gd", "2=10"},
    {"Visit every room except room 4.", "v1 v2 v3 v5", "", ""},
    {"Notify all rooms, room 3 first.", "n1 n2 n3 n4 n5", "n3<n1 n3<n2 n3<n4 n3<n5", ""},
    {"Go to the lobby.", "g0", "", ""},
    {"Notify room 1.", "n1", "", ""},
    {"remind room two that the exam ends in twenty five minutes", "n2", "", "2=25"},
    {"Tell the students in room 4 that 5 minutes remain.", "n4", "", "4=5"},
    {"Please remind everyone in exam room 3 that there are 30 minutes left.", "n3", "", "3=30"},
    {"Visit room 1, then room 2, then room 3.", "v1 v2 v3", "v1<v2 v2<v3", ""},
    {"Visit rooms 1, 2 and 3 in that order.", "v1 v2 v3", "v1<v2 v2<v3", ""},
    {"Notify room 2 before room 4.", "n2 n4", "n2<n4", ""},
    {"Visit room 3 after room 1.", "v3 v1", "v1<v3", ""},
    {"After visiting room 1, notify room 3.", "v1 n3", "v1<n3", ""},
    {"Before going to the dock, remind room 2 that the exam ends in 10 minutes.", "gd n2", "n2<gd", "2=10"},
    {"Check on room 5.", "v5", "", ""},
    {"Inspect rooms 2 and 4.", "v2 v4", "", ""},
    {"Kenny, go to room 3.", "g3", "", ""},
    {"Drive to room 1 and then return to the lobby.", "v1 g0", "v1<g0", ""},
    {"Notify every room.", "n1 n2 n3 n4 n5", "", ""},
    {"Remind each exam room that the exam ends in 20 minutes.", "n1 n2 n3 n4 n5", "",
     "1=20 2=20 3=20 4=20 5=20"},
    {"Notify all five rooms.", "n1 n2 n3 n4 n5", "", ""},
    {"Tell room 1 that the exam ends in 10 minutes and room 2 that it ends in 20 minutes.", "n1 n2", "",
     "1=10 2=20"},
    {"Remind room 1 that 10 minutes remain, then room 2.", "n1 n2", "n1<n2", "1=10 2=10"},
    {"Visit the lobby, then notify room 5.", "v0 n5", "v0<n5", ""},
    {"Go to room 2, then go to room 3.", "v2 g3", "v2<g3", ""},
    {"First visit room 4, then go to the dock.", "v4 gd", "v4<gd", ""},
    {"Visit room 1 and notify room 2.", "v1 n2", "", ""},
    {"Notify rooms 1 and 2, room 2 first.", "n1 n2", "n2<n1", ""},
    {"Notify all rooms, room 5 last.", "n1 n2 n3 n4 n5", "n1<n5 n2<n5 n3<n5 n4<n5", ""},
    {"Notify room 3 first, then the other rooms.", "n3 n1 n2 n4 n5", "n3<n1 n3<n2 n3<n4 n3<n5", ""},
    {"Remind room 4 first, then the rest.", "n4 n1 n2 n3 n5", "n4<n1 n4<n2 n4<n3 n4<n5", ""},
    {"Visit all rooms but room 2 and room 3.", "v1 v4 v5", "", ""},
    {"Visit every room except rooms 2 and 3.", "v1 v4 v5", "", ""},
    {"Notify every room apart from room 1.", "n2 n3 n4 n5", "", ""},
    {"Please check on exam room five.", "v5", "", ""},
    {"Could you visit room one and room three?", "v1 v3", "", ""},
    {"Tell room 3 there are fifteen minutes left.", "n3", "", "3=15"},
    {"Warn room 2 that only 5 minutes remain.", "n2", "", "2=5"},
    {"Inform rooms 4 and 5 that the exam ends in forty minutes.", "n4 n5", "", "4=40 5=40"},
    {"Alert room 1: 2 minutes left.", "n1", "", "1=2"},
    {"Remind room 5 with 10 minutes to go.", "n5", "", "5=10"},
    {"Go back to the dock.", "gd", "", ""},
    {"Return to the lobby.", "g0", "", ""},
    {"Head to room 4.", "g4", "", ""},
    {"Visit wp3.", "v3", "", ""},
    {"Notify wp1 and wp2.", "n1 n2", "", ""},
    {"Visit the lobby and the dock.", "v0 vd", "", ""},
    {"Notify room 1, room 2 and room 3 in that order.", "n1 n2 n3", "n1<n2 n2<n3", ""},
    {"Visit room 5, then room 4, and finally go to the lobby.", "v5 v4 g0", "v5<v4 v4<g0", ""},
    {"Visit room 1 then room 2 after that go to the dock.", "v1 v2 gd", "v1<v2 v2<gd", ""},
    {"Remind the dock then room 1 after that inform the lobby.", "nd n1 n0", "nd<n1 n1<n0", ""},
    {"Notify room 2. Then go to the dock.", "n2 gd", "n2<gd", ""},
    {"Visit room 1. Notify room 2.", "v1 n2", "", ""},
    {"Remind room three that the exam ends in one minute.", "n3", "", "3=1"},
    {"Notify the students of room 2 that the exam ends in 45 minutes, then visit room 3, then go to the "
     "dock.",
     "n2 v3 gd", "n2<v3 v3<gd", "2=45"},
    {"Visit all the rooms.", "v1 v2 v3 v4 v5", "", ""},
    {"Stop by room 2 and check on room 4.", "v2 v4", "", ""},
    {"Notify room 1 after visiting room 2.", "n1 v2", "v2<n1", ""},
    {"Go to the lobby after notifying room 3.", "g0 n3", "n3<g0", ""},
    {"Remind rooms one, three and five that there are twelve minutes left.", "n1 n3 n5", "",
     "1=12 3=12 5=12"},
    {"Visit rooms 2, 3 and 4, room 4 first.", "v2 v3 v4", "v4<v2 v4<v3", ""},
    {"Visit room 2 and room 1, then notify room 3 and room 4.", "v2 v1 n3 n4", "v2<n3 v2<n4 v1<n3 v1<n4", ""},
    {"Kenny, please notify room 4 that the exam ends in 8 minutes and then go back to the dock.", "n4 gd",
     "n4<gd", "4=8"},
    {"visit rooms one three and five", "v1 v3 v5", "", ""},
    {"notify all rooms room three first", "n1 n2 n3 n4 n5", "n3<n1 n3<n2 n3<n4 n3<n5", ""},
    {"Visit room 2 before room 1 and room 1 before room 3.", "v2 v1 v3", "v2<v1 v1<v3", ""},
};

void PrintTo(const Understood& u, std::ostream* os) { *os << u.text; }

class Understands : public testing::TestWithParam<Understood> {};

TEST_P(Understands, TheGoalsOrderAndMinutesSaid) {
    const Understood& u = GetParam();
    UnderstoodMission m;
    try {
        m = understand_text(u.text, campus());
    } catch (const TextError& e) {
        FAIL() << u.text << " -> " << e.what();
    }
    std::vector<std::string> goals;
    for (const auto& g : split(u.goals)) goals.push_back(goal(g));
    EXPECT_EQ(m.goals, goals) << u.text;
    std::set<std::pair<std::string, std::string>> order, expected;
    for (const auto& e : split(u.order))
        expected.insert({goal(e.substr(0, e.find('<'))), goal(e.substr(e.find('<') + 1))});
    order.insert(m.order.begin(), m.order.end());
    EXPECT_EQ(order, expected) << u.text;
    std::map<std::string, int> minutes;
    for (const auto& e : split(u.minutes))
        minutes["wp" + e.substr(0, e.find('='))] = std::stoi(e.substr(e.find('=') + 1));
    EXPECT_EQ(m.minutes, minutes) << u.text;
    EXPECT_EQ(m.summary.size(), m.goals.size()) << u.text;
}

INSTANTIATE_TEST_SUITE_P(Campus, Understands, testing::ValuesIn(understood));

struct Refused {
    std::string text;
    std::string phrase;      // the words the refusal names
    std::string suggestion;  // "" when none is expected
    std::size_t readings = 0;
};

const std::vector<Refused> refused = {
    {"Notify room 9.", "room 9", "room 5"},
    {"Visit the kitchen.", "kitchen", ""},
    {"Dance in room 2.", "Dance", ""},
    {"Go to the lobbby.", "lobbby", "Lobby"},
    {"Visit room 2 or room 3.", "or", "", 2},
    {"Remind room 2 in 10 minutes.", "in 10 minutes", "", 2},
    {"Check on room 5 in 20 minutes.", "in 20 minutes", ""},
    {"Remind room 1 that the exam ends in 120 minutes.", "120 minutes", ""},
    {"Go to room 1 and room 2.", "Go to room 1 and room 2", ""},
    {"Visit every room except the lobby.", "Lobby", ""},
    {"Notify all six rooms.", "six", ""},
    {"Visit room.", "room", ""},
    {"Remind room 3 that the exam is over.", "that the exam is over", ""},
    {"Visit room 1 quickly.", "quickly", ""},
    {"Room 3.", "Room 3", ""},
    {"Notify room 2 that 10 minutes and 5 minutes remain.", "5 minutes", ""},
    {"Visit room 3 before room 1 and room 1 before room 3.",
     "Visit room 3 before room 1 and room 1 before room 3.", ""},
    {"Notify room 0.", "room 0", "room 1"},
    {"Go to.", "to", ""},
    {"Tell room 4 that 7 people and 10 minutes remain.", "7", ""},
    {"Visit every room except room 1, room 2, room 3, room 4 and room 5.",
     "Visit every room except room 1, room 2, room 3, room 4 and room 5", ""},
    {"Remind room 1, then swim.", "swim", ""},
    {"Please.", "Please", ""},
    {"Tell room 2 that 10 minutes remain and room 2 that 5 minutes remain.", "", ""},
    {"Visit rooms 3 and 3.", "rooms 3 and 3", ""},
    {"Remind exam rooms 2, 4 and 2.", "exam rooms 2, 4 and 2", ""},
};

void PrintTo(const Refused& r, std::ostream* os) { *os << r.text; }

class Refuses : public testing::TestWithParam<Refused> {};

TEST_P(Refuses, NamingTheWordsAtFault) {
    const Refused& r = GetParam();
    try {
        understand_text(r.text, campus());
        FAIL() << "understood: " << r.text;
    } catch (const TextError& e) {
        if (!r.phrase.empty()) {
            EXPECT_EQ(e.phrase(), r.phrase) << r.text << " -> " << e.what();
        }
        EXPECT_EQ(e.suggestion(), r.suggestion) << r.text << " -> " << e.what();
        EXPECT_EQ(e.readings().size(), r.readings) << r.text << " -> " << e.what();
        EXPECT_NE(std::string(e.what()).find(e.phrase()), std::string::npos) << e.what();
    }
}

INSTANTIATE_TEST_SUITE_P(Campus, Refuses, testing::ValuesIn(refused));

TEST(MissionText, UnknownRoomListsTheWorldsRooms) {
    try {
        understand_text("Notify room 9.", campus());
        FAIL();
    } catch (const TextError& e) {
        EXPECT_NE(std::string(e.what()).find("rooms 1\u20135"), std::string::npos) << e.what();
    }
}

TEST(MissionText, AmbiguityGivesBothReadings) {
    try {
        understand_text("Visit room 2 or room 3.", campus());
        FAIL();
    } catch (const TextError& e) {
        ASSERT_EQ(e.readings().size(), 2u);
        EXPECT_EQ(e.readings()[0], "visit Room 2");
        EXPECT_EQ(e.readings()[1], "visit Room 3");
    }
}

TEST(MissionText, VocabularyComesFromTheWorldAndItsDomain) {
    const CommandVocabulary& v = campus();
    EXPECT_EQ(v.goal(Verb::notify, "wp3"), "(notified wp3)");
    EXPECT_EQ(v.goal(Verb::visit, "wp3"), "(visited wp3)");
    EXPECT_EQ(v.goal(Verb::go, "dock"), "(robot_at kenny dock)");
    EXPECT_EQ(v.rooms().size(), 5u);
    EXPECT_EQ(v.default_minutes, 5);
}

}  // namespace
}  // namespace plansim::mission
