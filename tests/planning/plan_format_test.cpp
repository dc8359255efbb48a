#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "planning/pddl/error.hpp"
#include "planning/plan/plan.hpp"

namespace fs = std::filesystem;
using plansim::pddl::PddlError;
using namespace plansim::plan;

namespace {

// The error a text gives, or "" when it parses.
std::string error_of(const std::string& text, const ParseOptions& options = {}) {
    try {
        parse_plan(text, "p.plan", options);
    } catch (const PddlError& e) {
        return e.what();
    }
    return "";
}

// Equal but for the source locations, which a printed plan cannot keep.
void expect_same_steps(const Plan& a, const Plan& b, const std::string& context) {
    ASSERT_EQ(a.steps.size(), b.steps.size()) << context;
    for (std::size_t i = 0; i < a.steps.size(); ++i) {
        EXPECT_EQ(a.steps[i].time, b.steps[i].time) << context << " step " << i;
        EXPECT_EQ(a.steps[i].action, b.steps[i].action) << context << " step " << i;
        EXPECT_EQ(a.steps[i].duration, b.steps[i].duration) << context << " step " << i;
    }
}

}  // namespace

TEST(PlanFormat, ReadsPopfSteps) {
    const Plan plan = parse_plan(
        "0.000: (goto_waypoint kenny wp0 wp1)  [10.000]\n"
        "10.001: (notify_waypoint kenny wp1)  [20.000]\n",
        "p.plan");
    ASSERT_EQ(plan.steps.size(), 2u);
    EXPECT_EQ(plan.steps[0].time, 0.0);
    EXPECT_EQ(plan.steps[0].action.name, "goto_waypoint");
    ASSERT_EQ(plan.steps[0].action.args.size(), 3u);
    EXPECT_EQ(plan.steps[0].action.args[0].name, "kenny");
    EXPECT_EQ(plan.steps[0].action.args[2].name, "wp1");
    EXPECT_EQ(plan.steps[0].duration, 10.0);
    EXPECT_EQ(plan.steps[1].time, 10.001);
    EXPECT_EQ(plan.steps[1].where, (plansim::pddl::SourceLocation{"p.plan", 2, 1}));
    EXPECT_DOUBLE_EQ(end_time(plan), 30.001);
}

TEST(PlanFormat, InstantaneousActionsCommentsBlankLinesAndCase) {
    const Plan plan = parse_plan(
        "; a plan\n"
        "\n"
        "   1.5 :(Pick-Up Block_A)   ; no duration\r\n"
        "\t2:(STACK a b)[ 1e0 ]\n"
        "3.000: (noop)\n",
        "p.plan");
    ASSERT_EQ(plan.steps.size(), 3u);
    EXPECT_EQ(plan.steps[0].time, 1.5);
    EXPECT_EQ(plan.steps[0].action.name, "pick-up");
    EXPECT_EQ(plan.steps[0].action.args[0].name, "block_a");
    EXPECT_FALSE(plan.steps[0].duration.has_value());
    EXPECT_EQ(plan.steps[0].where.line, 3);
    EXPECT_EQ(plan.steps[0].where.column, 4);
    EXPECT_EQ(plan.steps[1].action.name, "stack");
    EXPECT_EQ(plan.steps[1].duration, 1.0);
    EXPECT_TRUE(plan.steps[2].action.args.empty());
    EXPECT_EQ(to_text(plan),
              "1.500: (pick-up block_a)\n"
              "2.000: (stack a b)  [1.000]\n"
              "3.000: (noop)\n");
}

TEST(PlanFormat, EmptyTextIsAnEmptyPlan) {
    EXPECT_TRUE(parse_plan("", "p.plan").steps.empty());
    EXPECT_TRUE(parse_plan("; nothing\n\n", "p.plan").steps.empty());
    EXPECT_EQ(to_text(Plan{}), "");
    EXPECT_EQ(end_time(Plan{}), 0.0);
}

TEST(PlanFormat, LastPopfSolutionCounts) {
    // POPF's anytime search, as its standard output shows it.
    const std::string out =
        "Number of literals: 12\n"
        "Constructing lookup tables: [10%] [20%] [100%]\n"
        "Initial heuristic = 8.000\n"
        "b (7.000 | 10.000)b (6.000 | 20.001)\n"
        "; Plan found with metric 60.004\n"
        "; States evaluated so far: 20\n"
        "; Time 0.00\n"
        "0.000: (goto_waypoint kenny wp0 wp2)  [10.000]\n"
        "10.001: (goto_waypoint kenny wp2 wp1)  [10.000]\n"
        "20.002: (notify_waypoint kenny wp1)  [20.000]\n"
        "\n"
        " * All goal deadlines now no later than 60.004\n"
        "\n"
        "Resorting to best-first search\n"
        "b (1.000 | 30.002);;;; Solution Found\n"
        "; States evaluated: 31\n"
        "; Cost: 30.002\n"
        "; Time 0.01\n"
        "0.000: (goto_waypoint kenny wp0 wp1)  [10.000]\n"
        "10.001: (notify_waypoint kenny wp1)  [20.000]\n";
    const Plan plan = parse_plan(out, "popf.out", {.planner_output = true});
    ASSERT_EQ(plan.steps.size(), 2u);
    EXPECT_EQ(plan.steps[0].action.args[2].name, "wp1");
    EXPECT_EQ(plan.steps[0].where.line, 19);
    EXPECT_DOUBLE_EQ(end_time(plan), 30.001);
    // The same text is no plan file: its progress lines are errors there.
    EXPECT_EQ(error_of(out), "p.plan:1:1: expected a start time (a number), found 'Number'");
}

TEST(PlanFormat, SolutionCommentsSeparatePlansInAFile) {
    const Plan plan = parse_plan(
        "; Plan found with metric 20.000\n"
        "0.000: (a)  [10.000]\n"
        "10.001: (b)  [10.000]\n"
        "; Plan found with metric 10.000\n"
        "0.000: (c)  [10.000]\n",
        "p.plan");
    ASSERT_EQ(plan.steps.size(), 1u);
    EXPECT_EQ(plan.steps[0].action.name, "c");
}

TEST(PlanFormat, TimesGoingBackAfterABreakStartANewPlan) {
    const Plan plan = parse_plan(
        "0.000: (a)  [10.000]\n"
        "10.001: (b)  [10.000]\n"
        "\n"
        "0.000: (c)  [5.000]\n"
        "5.001: (d)  [5.000]\n",
        "p.plan");
    ASSERT_EQ(plan.steps.size(), 2u);
    EXPECT_EQ(plan.steps[0].action.name, "c");
    EXPECT_EQ(plan.steps[1].action.name, "d");
}

TEST(PlanFormat, UnsortedStepsStayOnePlan) {
    // The IPC format does not ask steps to be sorted; a validator judges them.
    const Plan plan = parse_plan(
        "5.000: (b)  [1.000]\n"
        "0.000: (a)  [1.000]\n"
        "; moved\n"
        "6.000: (c)  [1.000]\n",
        "p.plan");
    ASSERT_EQ(plan.steps.size(), 3u);
    EXPECT_EQ(plan.steps[1].action.name, "a");
}

TEST(PlanFormat, PlannerOutputBlocksEndAtAnyOtherLine) {
    const Plan plan = parse_plan(
        "0.000: (a)  [1.000]\n"
        "junk\n"
        "2.000: (b)  [1.000]\n",
        "p.out", {.planner_output = true});
    ASSERT_EQ(plan.steps.size(), 1u);
    EXPECT_EQ(plan.steps[0].action.name, "b");
}

TEST(PlanFormat, ErrorsNameLineColumnAndWhatWasExpected) {
    EXPECT_EQ(error_of("0.000: (a b"),
              "p.plan:1:12: expected ')' closing the action, found the end of the line");
    EXPECT_EQ(error_of("\n0.000 (a b)"), "p.plan:2:7: expected ':' after the start time, found '('");
    EXPECT_EQ(error_of("0.000: a b)"), "p.plan:1:8: expected '(' opening the action, found 'a'");
    EXPECT_EQ(error_of("0.000: ()"), "p.plan:1:9: expected the action's name, found ')'");
    EXPECT_EQ(error_of("0.000: (a (b))"), "p.plan:1:11: expected an object name or ')', found '('");
    EXPECT_EQ(
        error_of("0.000: (a ?x)"),
        "p.plan:1:11: expected an object name or ')' (a plan names objects, not variables), found '?x'");
    EXPECT_EQ(error_of("0.000: (a)  [1.0"),
              "p.plan:1:17: expected ']' closing the duration, found the end of the line");
    EXPECT_EQ(error_of("0.000: (a)  [x]"), "p.plan:1:14: expected a duration (a number), found 'x'");
    EXPECT_EQ(error_of("0.000: (a)  [1.0] x"),
              "p.plan:1:19: expected the end of the line after the duration, found 'x'");
    EXPECT_EQ(error_of("0.000: (a) x"),
              "p.plan:1:12: expected '[' opening the duration, or the end of the line, found 'x'");
    EXPECT_EQ(error_of("1.2.3: (a)"), "p.plan:1:1: expected a start time (a number), found '1.2.3:'");
    EXPECT_EQ(error_of("1e999: (a)"), "p.plan:1:1: expected a start time (a number), found '1e999:'");
    EXPECT_EQ(error_of("  \x01"), "p.plan:1:3: expected a start time (a number), found '\\x01'");
    // The planner-output mode skips text, but not a broken step.
    EXPECT_EQ(error_of("0.000: (a", {.planner_output = true}),
              "p.plan:1:10: expected ')' closing the action, found the end of the line");
}

TEST(PlanFormat, RandomBytesNeverCrash) {
    std::mt19937 rng(7);
    const std::string alphabet = "0123456789.:;()[] \n\tabc?-eE+\x01\xff";
    for (int round = 0; round < 2000; ++round) {
        std::string text;
        const int n = static_cast<int>(rng() % 200);
        for (int i = 0; i < n; ++i) text += alphabet[rng() % alphabet.size()];
        for (bool planner_output : {false, true}) {
            try {
                const Plan plan = parse_plan(text, "r.plan", {.planner_output = planner_output});
                // Whatever parses prints, and the print reads back to itself.
                const std::string printed = to_text(plan);
                const Plan again = parse_plan(printed, "again");
                EXPECT_EQ(again.steps.size(), plan.steps.size()) << text;
                EXPECT_EQ(to_text(again), printed) << text;
            } catch (const PddlError& e) {
                EXPECT_GE(e.where().line, 1);
                EXPECT_GE(e.where().column, 1);
            }
        }
    }
}

TEST(PlanFormat, PrintsThreeDecimalsLikePopf) {
    Plan plan;
    plan.steps.push_back({0.0, {"goto_waypoint", {{"kenny"}, {"wp0"}, {"wp1"}}}, 10.0, {}});
    plan.steps.push_back({10.0016, {"notify_waypoint", {{"kenny"}, {"wp1"}}}, 20.0, {}});
    plan.steps.push_back({-0.0, {"x", {}}, std::nullopt, {}});
    EXPECT_EQ(to_text(plan),
              "0.000: (goto_waypoint kenny wp0 wp1)  [10.000]\n"
              "10.002: (notify_waypoint kenny wp1)  [20.000]\n"
              "0.000: (x)\n");
    EXPECT_EQ(to_text(plan.steps[1].action), "(notify_waypoint kenny wp1)");
}

TEST(PlanFormat, ReadsAFileAndNamesAMissingOne) {
    const fs::path path = fs::temp_directory_path() / "plansim_plan_format_test.plan";
    {
        std::ofstream out(path);
        out << "0.000: (a x)  [1.000]\n";
    }
    const Plan plan = read_plan_file(path.string());
    ASSERT_EQ(plan.steps.size(), 1u);
    EXPECT_EQ(plan.steps[0].where.file, path.string());
    fs::remove(path);
    try {
        read_plan_file(path.string());
        FAIL() << "a missing file must throw";
    } catch (const PddlError& e) {
        EXPECT_EQ(e.where().file, path.string());
        EXPECT_EQ(e.where().line, 0);
    }
}

// Every reference plan and every altered copy of it under
// ../shared/benchmarks/plans parses (the alterations are semantic, never
// syntactic), and printing then parsing again gives the same steps.
TEST(PlanFormat, BenchmarkPlansParseAndRoundTrip) {
    const fs::path dir = fs::path(PLANSIM_SHARED_DIR) / "benchmarks" / "plans";
    if (!fs::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
    int count = 0;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        if (!entry.is_regular_file() || entry.path().extension() != ".plan") continue;
        ++count;
        const std::string file = entry.path().string();
        Plan plan;
        try {
            plan = read_plan_file(file);
        } catch (const PddlError& e) {
            ADD_FAILURE() << e.what();
            continue;
        }
        std::ifstream in(file);
        std::stringstream text;
        text << in.rdbuf();
        std::size_t step_lines = 0;
        std::string line;
        while (std::getline(text, line))
            if (line.find('(') != std::string::npos && line.find(';') == std::string::npos) ++step_lines;
        EXPECT_EQ(plan.steps.size(), step_lines) << file;
        expect_same_steps(plan, parse_plan(to_text(plan), "printed"), file);
        EXPECT_EQ(to_text(parse_plan(to_text(plan), "printed")), to_text(plan)) << file;
    }
    EXPECT_GT(count, 0) << "no .plan file under " << dir;
}
