// The scaled exam-reminder scenario: the generated problems parse with their
// domains, the five-room one is the shipped mission, the campus distances are
// a corridor metric, and the planner solves them with plans the validator accepts.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "planning/pddl/parser.hpp"
#include "planning/planner/planner.hpp"
#include "planning/scenario/exam_reminder.hpp"
#include "planning/validation/validator.hpp"

namespace {

using namespace plansim;

const std::string kDir = PLANSIM_SOURCE_DIR "/pddl/exam_reminder/";

const pddl::Domain& domain(bool distance) {
    static const pddl::Domain paper = pddl::read_domain_file(kDir + "domain.pddl");
    static const pddl::Domain campus = pddl::read_domain_file(kDir + "domain_distance.pddl");
    return distance ? campus : paper;
}

pddl::Problem generated(int rooms, bool distance, uint64_t seed = 1) {
    return pddl::parse_problem(scenario::exam_reminder_problem(rooms, distance, seed), "generated.pddl",
                               domain(distance));
}

std::vector<pddl::Atom> sorted(std::vector<pddl::Atom> atoms) {
    std::sort(atoms.begin(), atoms.end());
    return atoms;
}

TEST(ExamReminderScenario, FiveRoomsIsTheShippedMission) {
    const pddl::Problem shipped = pddl::read_problem_file(kDir + "problem.pddl", domain(false));
    const pddl::Problem five = generated(5, false);
    EXPECT_EQ(five.objects, shipped.objects);
    EXPECT_EQ(sorted(five.init), sorted(shipped.init));
    EXPECT_EQ(five.goal, shipped.goal);
    EXPECT_EQ(five.metric, shipped.metric);
}

TEST(ExamReminderScenario, SameSeedSameTextOtherSeedOtherCampus) {
    EXPECT_EQ(scenario::exam_reminder_problem(30, true, 7), scenario::exam_reminder_problem(30, true, 7));
    EXPECT_NE(scenario::exam_reminder_problem(30, true, 7), scenario::exam_reminder_problem(30, true, 8));
    EXPECT_THROW(scenario::exam_reminder_problem(0, false, 1), std::invalid_argument);
}

// Every ordered pair of distinct waypoints is connected, with a positive,
// symmetric distance that no detour through a third waypoint beats.
TEST(ExamReminderScenario, CampusDistancesAreACorridorMetric) {
    const int rooms = 20, n = rooms + 1;
    const pddl::Problem p = generated(rooms, true, 3);
    std::map<std::pair<std::string, std::string>, double> d;
    for (const auto& f : p.init_fluents)
        if (f.head.name == "distance") d[{f.head.args[0].name, f.head.args[1].name}] = f.value;
    ASSERT_EQ(d.size(), static_cast<size_t>(n * (n - 1)));
    EXPECT_EQ(p.init.size(), static_cast<size_t>(n * (n - 1) + 1));  // connected + robot_at
    auto at = [&](int i, int j) { return d.at({"wp" + std::to_string(i), "wp" + std::to_string(j)}); };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            if (i == j) continue;
            EXPECT_GT(at(i, j), 0.0);
            EXPECT_EQ(at(i, j), at(j, i));
            for (int k = 0; k < n; ++k) {
                if (k == i || k == j) continue;
                EXPECT_LE(at(i, j), at(i, k) + at(k, j) + 1e-9);
            }
        }
}

void expect_solved(int rooms, bool distance) {
    const pddl::Problem problem = generated(rooms, distance);
    planner::PlannerOptions options;
    options.time_limit_s = 30.0;
    options.anytime = false;  // the first plan is what this test is about
    const planner::PlanResult r = planner::solve(domain(distance), problem, options);
    ASSERT_TRUE(planner::is_solved(r.status)) << planner::to_string(r.status) << ": " << r.message;
    ASSERT_TRUE(r.plan.has_value());
    const auto verdict = validation::validate(domain(distance), problem, *r.plan);
    EXPECT_TRUE(verdict.valid) << verdict.reason;
    EXPECT_NEAR(verdict.makespan, r.makespan, 1e-6);
}

TEST(ExamReminderScenario, PlannerSolvesFiveRooms) { expect_solved(5, false); }
TEST(ExamReminderScenario, PlannerSolvesTwentyRooms) { expect_solved(20, false); }
TEST(ExamReminderScenario, PlannerSolvesFiveCampusRooms) { expect_solved(5, true); }
TEST(ExamReminderScenario, PlannerSolvesTwentyCampusRooms) { expect_solved(20, true); }

}  // namespace
