// The external planner adapter, run on real commands: the plansim binary's
// own `plan` subcommand as a well-behaved planner, and shell commands that
// misbehave the ways real planners do (hang, print nonsense, fail, print
// several plans, print a lot, leave processes behind).
#include "planning/planner/external_planner.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
#include "tests/planning/roads_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using namespace plansim;
using planner::ExternalPlannerOptions;
using planner::PlanResult;
using planner::PlanStatus;
using Clock = std::chrono::steady_clock;
using test_support::kRoadsDomain;

const std::string kPlansim = PLANSIM_BINARY_DIR "/planning/plansim";

// Roads a-b, b-c and a-c, 5 s each: (drive a c) is the best plan for (at c).
const char* kProblem = R"((define (problem triangle) (:domain roads)
  (:objects a b c - place)
  (:init (at a) (road a b) (road b c) (road a c))
  (:goal (at c)))
)";

const char* kDirect = "0.000: (drive a c)  [5.000]";
const char* kDetour = "0.000: (drive a b)  [5.000]\n5.001: (drive b c)  [5.000]";

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class ExternalPlanner : public ::testing::Test {
protected:
    void SetUp() override {
        domain_ = pddl::parse_domain(kRoadsDomain, "domain.pddl");
        problem_ = pddl::parse_problem(kProblem, "problem.pddl", domain_);
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("plansim_external_test_" + std::to_string(::getpid()) + "_" + info->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // `shell` needs no placeholder of its own: the files' paths are appended
    // as a comment (which leaves the exit status alone), so every template names both.
    PlanResult run(const std::string& shell, double time_limit_s = 5.0,
                   const std::atomic<bool>* cancel = nullptr) {
        ExternalPlannerOptions o;
        o.command_template = shell + "\n# {domain} {problem}";
        o.time_limit_s = time_limit_s;
        o.cancel = cancel;
        return planner::solve_external(domain_, problem_, kRoadsDomain, kProblem, o);
    }

    // What a command writes for the test to read afterwards.
    std::string out_path(const std::string& name) const {
        return planner::shell_quote((dir_ / name).string());
    }

    pddl::Domain domain_;
    pddl::Problem problem_;
    fs::path dir_;
};

// Running or sleeping, not dead: a killed process may linger as a zombie
// until whoever inherited it reaps it.
bool alive(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return false;
    const auto paren = line.rfind(')');
    return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] != 'Z';
}

// A printf of `lines` as the planner's stdout.
std::string prints(const std::string& lines) { return "printf '%s\\n' " + planner::shell_quote(lines); }

// ---------------------------------------------------------------------------
// The command line
// ---------------------------------------------------------------------------

TEST(ExternalPlannerCommand, PlaceholdersBecomeQuotedPaths) {
    EXPECT_EQ(planner::expand_command("popf {domain} {problem}", "/tmp/x/domain.pddl", "/tmp/x/p.pddl", 10),
              "popf '/tmp/x/domain.pddl' '/tmp/x/p.pddl'");
    EXPECT_EQ(planner::expand_command("timeout {time} tfd {problem} {domain} {domain}", "d", "p", 2.5),
              "timeout 2.5 tfd 'p' 'd' 'd'");
}

TEST(ExternalPlannerCommand, QuotingSurvivesTheShell) {
    EXPECT_EQ(planner::shell_quote("it's"), "'it'\\''s'");
    // Text a placeholder brings in is not expanded again, and the shell reads
    // the quoted path back exactly.
    EXPECT_EQ(planner::expand_command("{domain}", "{problem} $(x) 'q'", "p", 1),
              "'{problem} $(x) '\\''q'\\'''");
}

TEST_F(ExternalPlanner, TemplateWithoutBothPlaceholdersIsRefused) {
    ExternalPlannerOptions o;
    o.command_template = "popf {domain}";
    const PlanResult r = planner::solve_external(domain_, problem_, kRoadsDomain, kProblem, o);
    EXPECT_EQ(r.status, PlanStatus::InternalError);
    EXPECT_NE(r.message.find("{problem}"), std::string::npos) << r.message;
}

// ---------------------------------------------------------------------------
// A real planner: plansim's own `plan` subcommand
// ---------------------------------------------------------------------------

// CLI11 answers --help at the top level even without such a subcommand, so
// the help text itself must describe `plan`.
bool plansim_can_plan() {
    const std::string command = planner::shell_quote(kPlansim) + " plan --help 2>&1";
    FILE* help = ::popen(command.c_str(), "r");
    if (!help) return false;
    std::string text;
    char buffer[4096];
    for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, help)) > 0;) text.append(buffer, n);
    return ::pclose(help) == 0 && text.find("--time-limit") != std::string::npos;
}

void expect_valid(const PlanResult& r, const pddl::Domain& d, const pddl::Problem& p) {
    ASSERT_EQ(r.status, PlanStatus::SolvedSatisficing) << planner::to_string(r.status) << ": " << r.message;
    ASSERT_TRUE(r.plan.has_value());
    EXPECT_FALSE(r.plan->steps.empty());
    const auto v = validation::validate(d, p, *r.plan);
    EXPECT_TRUE(v.valid) << v.reason;
    EXPECT_NEAR(v.makespan, r.makespan, 1e-9);
}

TEST_F(ExternalPlanner, PlansimPlanSolvesInlineProblem) {
    if (!plansim_can_plan()) GTEST_SKIP() << kPlansim << " has no working 'plan' subcommand";
    ExternalPlannerOptions o;
    o.command_template = planner::shell_quote(kPlansim) + " plan {domain} {problem} --time-limit {time}";
    o.time_limit_s = 10;
    const PlanResult r = planner::solve_external(domain_, problem_, o);  // texts printed from the models
    expect_valid(r, domain_, problem_);
}

TEST_F(ExternalPlanner, PlansimPlanSolvesExamReminder) {
    if (!plansim_can_plan()) GTEST_SKIP() << kPlansim << " has no working 'plan' subcommand";
    const std::string dir = PLANSIM_SOURCE_DIR "/pddl/exam_reminder/";
    const std::string domain_text = slurp(dir + "domain.pddl"), problem_text = slurp(dir + "problem.pddl");
    const auto d = pddl::parse_domain(domain_text, "domain.pddl");
    const auto p = pddl::parse_problem(problem_text, "problem.pddl", d);
    ExternalPlannerOptions o;
    o.command_template = planner::shell_quote(kPlansim) + " plan {domain} {problem} --time-limit 3";
    o.time_limit_s = 20;
    const PlanResult r = planner::solve_external(d, p, domain_text, problem_text, o);
    expect_valid(r, d, p);
}

// ---------------------------------------------------------------------------
// Planners that behave
// ---------------------------------------------------------------------------

TEST_F(ExternalPlanner, PlanIsReadAndValidated) {
    const PlanResult r = run(prints(std::string("; a comment\n") + kDirect));
    expect_valid(r, domain_, problem_);
    EXPECT_EQ(plan::to_text(*r.plan), std::string(kDirect) + "\n");
    EXPECT_NEAR(r.makespan, 5.0, 1e-9);
    EXPECT_EQ(r.stats.plan_makespans.size(), 1u);
}

// POPF's anytime output: progress lines, then plans, each better than the last.
TEST_F(ExternalPlanner, LastOfTwoPlanBlocksCounts) {
    const PlanResult r = run(prints(std::string("Initial heuristic = 2\nb (1.000 | 10.001)\n") +
                                    "; Plan found with metric 10.001\n" + kDetour +
                                    "\nb (0.000 | 5.000)\n; Plan found with metric 5.000\n" + kDirect));
    expect_valid(r, domain_, problem_);
    EXPECT_EQ(plan::to_text(*r.plan), std::string(kDirect) + "\n");
}

// The last block counts even when it is the worse one: here it is invalid,
// and the valid first block must not be returned in its place.
TEST_F(ExternalPlanner, LastBlockCountsEvenWhenInvalid) {
    const PlanResult r =
        run(prints(std::string("; Plan found\n") + kDirect + "\n; Plan found\n0.000: (drive b c)  [5.000]"));
    EXPECT_EQ(r.status, PlanStatus::InternalError) << r.message;
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_NE(r.message.find("invalid"), std::string::npos) << r.message;
}

// A valid plan printed before the limit still counts when the planner keeps
// searching until it is killed (an anytime planner's normal end).
TEST_F(ExternalPlanner, PlanPrintedBeforeTheLimitCounts) {
    const auto t0 = Clock::now();
    const PlanResult r = run(prints(kDirect) + "; sleep 30", 0.5);
    EXPECT_LT(since(t0), 3.0);
    expect_valid(r, domain_, problem_);
    EXPECT_NE(r.message.find("time limit"), std::string::npos) << r.message;
}

TEST_F(ExternalPlanner, ReportedUnsolvable) {
    const PlanResult r = run(prints(";; Problem unsolvable!"));
    EXPECT_EQ(r.status, PlanStatus::UnsolvableIncompletely) << r.message;
    EXPECT_FALSE(r.plan.has_value());
}

// ---------------------------------------------------------------------------
// Planners that misbehave
// ---------------------------------------------------------------------------

TEST_F(ExternalPlanner, HangingPlannerIsKilledAtTheLimit) {
    const auto t0 = Clock::now();
    const PlanResult r = run("sleep 30", 0.5);
    const double seconds = since(t0);
    std::printf("[ info     ] 0.5 s limit: 'sleep 30' returned after %.3f s\n", seconds);
    EXPECT_EQ(r.status, PlanStatus::Timeout) << r.message;
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_GE(seconds, 0.5);
    EXPECT_LT(seconds, 2.0);
}

TEST_F(ExternalPlanner, InvalidPlanIsRejectedWithTheReason) {
    const PlanResult r = run("echo '0.000: (bogus)  [1.000]'");
    EXPECT_EQ(r.status, PlanStatus::InternalError) << planner::to_string(r.status);
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_FALSE(planner::is_solved(r.status));
    EXPECT_NE(r.message.find("invalid"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("bogus"), std::string::npos) << r.message;
    EXPECT_EQ(r.stats.rejected_plans, 1u);
}

TEST_F(ExternalPlanner, FailingCommandReportsExitCodeAndStderr) {
    const PlanResult r = run("echo 'cannot read the domain' >&2; exit 3");
    EXPECT_EQ(r.status, PlanStatus::InternalError);
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_NE(r.message.find("exited with code 3"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("cannot read the domain"), std::string::npos) << r.message;
}

TEST_F(ExternalPlanner, MissingPlannerIsAFailure) {
    const PlanResult r = run("no-such-planner-plansim-test");
    EXPECT_EQ(r.status, PlanStatus::InternalError);
    EXPECT_NE(r.message.find("code 127"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("not found"), std::string::npos) << r.message;
}

TEST_F(ExternalPlanner, SilentSuccessIsNoPlan) {
    const PlanResult r = run("true");
    EXPECT_EQ(r.status, PlanStatus::InternalError);
    EXPECT_NE(r.message.find("no plan"), std::string::npos) << r.message;
}

TEST_F(ExternalPlanner, MalformedStepIsNotAPlan) {
    const PlanResult r = run(prints("0.000: (drive a c  [5.000]"));
    EXPECT_EQ(r.status, PlanStatus::InternalError);
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_NE(r.message.find("not a plan"), std::string::npos) << r.message;
}

// Megabytes on both pipes at once: a reader that drained one pipe before the
// other would leave the planner blocked on a full pipe until the limit.
TEST_F(ExternalPlanner, LargeOutputOnBothPipesDoesNotDeadlock) {
    const auto t0 = Clock::now();
    const PlanResult r =
        run("yes 'progress on stderr' | head -c 4000000 >&2 &\n"
            "yes '; progress' | head -c 8000000\necho\n" +
                prints(kDirect) + "\nwait",
            20.0);
    const double seconds = since(t0);
    std::printf("[ info     ] 12 MB of output read in %.3f s\n", seconds);
    expect_valid(r, domain_, problem_);
    EXPECT_LT(seconds, 10.0);
}

// The shell exits at once; the sleep it left behind holds stdout open and
// must neither keep the adapter waiting nor outlive the run.
TEST_F(ExternalPlanner, LeftoverProcessesAreKilled) {
    const auto t0 = Clock::now();
    const PlanResult r = run("sleep 30 & echo $! > " + out_path("pid") + "\n" + prints(kDirect), 10.0);
    EXPECT_LT(since(t0), 3.0);
    expect_valid(r, domain_, problem_);
    const pid_t leftover = static_cast<pid_t>(std::stol(slurp(dir_ / "pid")));
    bool gone = false;  // dead: no process, or a zombie that init has yet to reap
    for (int i = 0; i < 100 && !gone; ++i) {
        gone = !alive(leftover);
        if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_TRUE(gone) << "the background sleep " << leftover << " survived the run";
}

TEST_F(ExternalPlanner, CancellationKillsThePlanner) {
    std::atomic<bool> cancel{false};
    Clock::time_point set_at;
    std::thread canceller([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        set_at = Clock::now();
        cancel.store(true);
    });
    const PlanResult r = run("sleep 30", 60.0, &cancel);
    const double latency = std::chrono::duration<double>(Clock::now() - set_at).count();
    canceller.join();
    std::printf("[ info     ] cancelled: returned %.1f ms after the flag was set\n", latency * 1000);
    EXPECT_EQ(r.status, PlanStatus::Cancelled) << r.message;
    EXPECT_LT(latency, 1.0);
}

// The planner reads exactly the texts given, from a private directory (its
// working directory too) that is gone once the run is over.
TEST_F(ExternalPlanner, FilesArePrivateAndRemoved) {
    const PlanResult r =
        run("cp {domain} " + out_path("domain") + "; cp {problem} " + out_path("problem") +
            "; stat -c %a . > " + out_path("mode") + "; pwd > " + out_path("cwd") + "\n" + prints(kDirect));
    expect_valid(r, domain_, problem_);
    EXPECT_EQ(slurp(dir_ / "domain"), kRoadsDomain);
    EXPECT_EQ(slurp(dir_ / "problem"), kProblem);
    EXPECT_EQ(slurp(dir_ / "mode"), "700\n");
    std::string cwd = slurp(dir_ / "cwd");
    ASSERT_FALSE(cwd.empty());
    cwd.pop_back();
    EXPECT_NE(cwd.find("plansim-planner-"), std::string::npos) << cwd;
    EXPECT_FALSE(fs::exists(cwd)) << cwd << " was left behind";
}

}  // namespace
