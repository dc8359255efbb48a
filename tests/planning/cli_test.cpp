// The plansim command line as scripts see it: the built binary run on good and
// bad inputs, its stdout, stderr and exit code checked (docs/architecture.md, "Command line").
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

extern char** environ;

namespace {

const std::string kPlansim = PLANSIM_BINARY_DIR "/planning/plansim";
const std::string kScenario = PLANSIM_SOURCE_DIR "/pddl/exam_reminder/";

struct Result {
    int code = -1;
    std::string out, err;
    std::string first_line() const { return out.substr(0, out.find('\n')); }
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_TRUE(fs::exists(kPlansim)) << kPlansim << " is not built";
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("plansim_cli_test_" + std::to_string(::getpid()) + "_" + info->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string write(const std::string& name, const std::string& text) {
        const fs::path p = dir_ / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }

    // Runs plansim with `args` (no shell), stdout and stderr captured.
    Result run(const std::vector<std::string>& args) {
        const std::string out = (dir_ / "stdout").string(), err = (dir_ / "stderr").string();
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        std::vector<std::string> argv_s{kPlansim};
        argv_s.insert(argv_s.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& a : argv_s) argv.push_back(a.data());
        argv.push_back(nullptr);
        pid_t pid = 0;
        Result r;
        if (posix_spawn(&pid, kPlansim.c_str(), &actions, nullptr, argv.data(), environ) != 0) {
            posix_spawn_file_actions_destroy(&actions);
            ADD_FAILURE() << "cannot start " << kPlansim;
            return r;
        }
        posix_spawn_file_actions_destroy(&actions);
        int status = 0;
        waitpid(pid, &status, 0);
        EXPECT_TRUE(WIFEXITED(status)) << "plansim died (signal " << WTERMSIG(status) << ")";
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        r.out = slurp(out);
        r.err = slurp(err);
        return r;
    }

    fs::path dir_;
};

// One "FILE:LINE:COL: message" line, for `file`.
::testing::AssertionResult located(const std::string& err, const std::string& file) {
    auto digits = [&](std::size_t& at) {
        const std::size_t from = at;
        while (at < err.size() && err[at] >= '0' && err[at] <= '9') ++at;
        return at > from;
    };
    std::size_t at = file.size();
    const bool ok = err.rfind(file + ":", 0) == 0 && (++at, digits(at)) && at < err.size() &&
                    err[at++] == ':' && digits(at) && err.compare(at, 2, ": ") == 0 && err.size() > at + 3 &&
                    err.find('\n') == err.size() - 1;
    if (ok) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "stderr is not one line '" << file << ":LINE:COL: message': " << err;
}

const std::string kPaperDomain = kScenario + "domain.pddl";
const std::string kPaperProblem = kScenario + "problem.pddl";
const std::string kDistanceDomain = kScenario + "domain_distance.pddl";
const std::string kDistanceProblem = kScenario + "problem_distance.pddl";

}  // namespace

// --- check ---------------------------------------------------------------------

TEST_F(Cli, CheckAcceptsTheScenario) {
    const Result ok = run({"check", kPaperDomain, kDistanceDomain, kPaperProblem, kDistanceProblem});
    EXPECT_EQ(ok.code, 0) << ok.err;
    EXPECT_EQ(ok.err, "");
    // Each problem is read with the domain it names, not merely the first one given.
    EXPECT_NE(ok.out.find(kDistanceProblem + ": problem exam_reminder_distance_five_rooms (domain "
                                             "exam_reminder_distance)"),
              std::string::npos)
        << ok.out;
}

TEST_F(Cli, CheckFindsTheDomainBesideAProblem) {
    // problem_distance.pddl -> domain_distance.pddl, problem.pddl -> domain.pddl.
    Result r = run({"check", kDistanceProblem});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("(domain exam_reminder_distance)"), std::string::npos) << r.out;
    r = run({"check", kPaperProblem});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("(domain exam_reminder)"), std::string::npos) << r.out;
    // The IPC's one domain per problem: domain-p01.pddl beside p01.pddl.
    const std::string domain = slurp(kPaperDomain), problem = slurp(kPaperProblem);
    write("ipc/domain.pddl", "(define (domain other) (:requirements :strips))");
    write("ipc/domain-p01.pddl", domain);
    r = run({"check", write("ipc/p01.pddl", problem)});
    EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(Cli, CheckNeedsADomainForAProblem) {
    const std::string lone = write("lone/problem.pddl", slurp(kPaperProblem));
    const Result r = run({"check", lone});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(located(r.err, lone));
    EXPECT_NE(r.err.find("needs its domain 'exam_reminder'"), std::string::npos) << r.err;
}

TEST_F(Cli, CheckReportsEveryBadFileWithItsLocation) {
    const std::string bad_type =
        write("bad_type.pddl", "(define (domain x)\n  (:predicates (p ?a - foo)))\n");
    const std::string unbalanced = write("unbalanced.pddl", "(define (domain x)\n  (:predicates (p ?a)\n");
    const std::string empty = write("empty.pddl", "");
    const std::string missing = (dir_ / "missing.pddl").string();
    const std::string good = kPaperDomain;
    for (const auto& f : {bad_type, unbalanced, empty, missing}) {
        const Result r = run({"check", good, f});
        EXPECT_EQ(r.code, 1) << f;
        EXPECT_TRUE(located(r.err, f)) << f;
        EXPECT_NE(r.out.find(good + ": domain exam_reminder"), std::string::npos);
    }
    Result r = run({"check", bad_type});
    EXPECT_EQ(r.err.rfind(bad_type + ":2:", 0), 0u) << r.err;
    r = run({"check", missing});
    EXPECT_EQ(r.err.rfind(missing + ":0:0: ", 0), 0u) << r.err;
    // Two bad files: two errors.
    r = run({"check", bad_type, unbalanced});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(bad_type + ":"), std::string::npos);
    EXPECT_NE(r.err.find(unbalanced + ":"), std::string::npos);
    // A problem whose own text is wrong, read with its domain.
    const std::string bad_problem =
        write("bad_problem.pddl",
              "(define (problem q) (:domain exam_reminder)\n (:objects kenny - robot)\n"
              " (:init (robot_at kenny wp9))\n (:goal (and)))\n");
    r = run({"check", kPaperDomain, bad_problem});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(located(r.err, bad_problem));
    EXPECT_EQ(r.err.rfind(bad_problem + ":3:", 0), 0u) << r.err;
}

TEST_F(Cli, CheckSurvivesRandomBytes) {
    std::mt19937 rng(11);
    std::string bytes(200000, '\0');
    for (auto& c : bytes) c = static_cast<char>(rng() % 256);
    const std::string f = write("random.pddl", bytes);
    const Result r = run({"check", f});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(located(r.err, f));
}

// --- print ---------------------------------------------------------------------

TEST_F(Cli, PrintWritesPddlThatReadsBackTheSame) {
    for (const auto& [domain, problem] :
         {std::pair{kPaperDomain, kPaperProblem}, std::pair{kDistanceDomain, kDistanceProblem}}) {
        const Result d = run({"print", domain});
        ASSERT_EQ(d.code, 0) << d.err;
        EXPECT_EQ(d.out.rfind("(define (domain ", 0), 0u) << d.out;
        const Result p = run({"print", problem, "--domain", domain});
        ASSERT_EQ(p.code, 0) << p.err;
        EXPECT_EQ(p.out.rfind("(define (problem ", 0), 0u) << p.out;
        // Printed again, the print does not change.
        const std::string d2 = write("printed/domain.pddl", d.out);
        const std::string p2 = write("printed/problem.pddl", p.out);
        EXPECT_EQ(run({"print", d2}).out, d.out);
        EXPECT_EQ(run({"print", p2}).out, p.out);  // finds printed/domain.pddl beside it
        EXPECT_EQ(run({"check", d2, p2}).code, 0);
    }
}

TEST_F(Cli, PrintReportsErrorsLikeCheck) {
    const std::string bad = write("bad.pddl", "(define (domain x)\n  (:predicates (p ?a - foo)))\n");
    Result r = run({"print", bad});
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.out, "");
    EXPECT_TRUE(located(r.err, bad));
    const std::string lone = write("lone/problem.pddl", slurp(kPaperProblem));
    r = run({"print", lone});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(located(r.err, lone));
}

// --- validate ------------------------------------------------------------------

TEST_F(Cli, ValidateAcceptsTheScenarioPlans) {
    Result r = run({"validate", kPaperDomain, kPaperProblem, kScenario + "problem.plan"});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.first_line(), "valid makespan=150.009");
    r = run({"validate", kDistanceDomain, kDistanceProblem, kScenario + "problem_distance.plan"});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.first_line(), "valid makespan=530.009");
}

TEST_F(Cli, ValidateShowsWhatTheDistanceVariantFixes) {
    // One room to notify; the robot drives on to wp2 while still speaking in
    // wp1. The paper's domain asks for the robot in the room only at the start
    // of notify_waypoint, so it accepts that; the distance variant does not.
    const std::string objects = "(:objects wp0 wp1 wp2 - waypoint kenny - robot)\n";
    const std::string goal = "(:goal (notified wp1)))\n";
    const std::string paper = write("paper.pddl", "(define (problem one_room) (:domain exam_reminder)\n" +
                                                      objects + "(:init (robot_at kenny wp0))\n" + goal);
    const std::string distance =
        write("distance.pddl", "(define (problem one_room) (:domain exam_reminder_distance)\n" + objects +
                                   "(:init (robot_at kenny wp0) (= (speed kenny) 0.2)\n"
                                   "  (connected wp0 wp1) (connected wp1 wp2)\n"
                                   "  (= (distance wp0 wp1) 14) (= (distance wp1 wp2) 12))\n" +
                                   goal);
    Result r = run({"validate", kPaperDomain, paper,
                    write("paper.plan",
                          "0.000: (goto_waypoint kenny wp0 wp1)  [10.000]\n"
                          "10.001: (notify_waypoint kenny wp1)  [20.000]\n"
                          "10.002: (goto_waypoint kenny wp1 wp2)  [10.000]\n")});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.first_line(), "valid makespan=30.001");
    r = run({"validate", kDistanceDomain, distance,
             write("distance.plan",
                   "0.000: (goto_waypoint kenny wp0 wp1)  [70.000]\n"
                   "70.001: (notify_waypoint kenny wp1)  [20.000]\n"
                   "70.002: (goto_waypoint kenny wp1 wp2)  [60.000]\n")});
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_EQ(r.first_line().rfind("invalid: ", 0), 0u) << r.out;
    EXPECT_NE(r.out.find("robot_at"), std::string::npos) << r.out;
    // Staying until the notification ends is valid there.
    r = run({"validate", kDistanceDomain, distance,
             write("stay.plan",
                   "0.000: (goto_waypoint kenny wp0 wp1)  [70.000]\n"
                   "70.001: (notify_waypoint kenny wp1)  [20.000]\n"
                   "90.002: (goto_waypoint kenny wp1 wp2)  [60.000]\n")});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.first_line(), "valid makespan=150.002");
}

TEST_F(Cli, ValidateSaysInvalidWithAReason) {
    const std::string short_plan = write("short.plan", "0.000: (goto_waypoint kenny wp0 wp1)  [10.000]\n");
    Result r = run({"validate", kPaperDomain, kPaperProblem, short_plan});
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.first_line().rfind("invalid: ", 0), 0u) << r.out;
    EXPECT_GT(r.first_line().size(), std::string("invalid: ").size());
    const std::string unknown = write("unknown.plan", "0.000: (fly kenny wp0 wp1)  [10.000]\n");
    r = run({"validate", kPaperDomain, kPaperProblem, unknown});
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.first_line().rfind("invalid: ", 0), 0u) << r.out;
}

TEST_F(Cli, ValidateReadsPlannerOutput) {
    const std::string out = write("popf.out",
                                  "Number of literals: 12\n"
                                  "; Plan found with metric 20.001\n"
                                  "0.000: (goto_waypoint kenny wp0 wp1)  [10.000]\n"
                                  "\nb (1.000 | 10.000);;;; Solution Found\n" +
                                      slurp(kScenario + "problem.plan"));
    Result r = run({"validate", kPaperDomain, kPaperProblem, out});
    EXPECT_EQ(r.code, 2) << "a planner's output is no plan file";
    r = run({"validate", "--planner-output", kPaperDomain, kPaperProblem, out});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.first_line(), "valid makespan=150.009");
}

TEST_F(Cli, ValidateExitsTwoOnUnusableInput) {
    const std::string plan = kScenario + "problem.plan";
    const std::string bad_plan = write("bad.plan", "0.000: (goto_waypoint kenny wp0 wp1  [10.000]\n");
    const std::string bad_domain = write("bad.pddl", "(define (domain x)\n  (:predicates (p ?a - foo)))\n");
    const std::string missing = (dir_ / "missing.plan").string();
    for (const auto& [args, file] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{kPaperDomain, kPaperProblem, bad_plan}, bad_plan},
             {{kPaperDomain, kPaperProblem, missing}, missing},
             {{bad_domain, kPaperProblem, plan}, bad_domain},
             {{kPaperDomain, kDistanceProblem, plan}, kDistanceProblem},  // a problem of another domain
         }) {
        std::vector<std::string> argv{"validate"};
        argv.insert(argv.end(), args.begin(), args.end());
        const Result r = run(argv);
        EXPECT_EQ(r.code, 2) << file << "\n" << r.out << r.err;
        EXPECT_EQ(r.out, "") << file;
        EXPECT_TRUE(located(r.err, file));
    }
    const Result r = run({"validate", kPaperDomain, kPaperProblem, bad_plan});
    EXPECT_EQ(r.err, bad_plan + ":1:38: expected an object name or ')', found '['\n");
}

TEST_F(Cli, ValidateAgreesWithTheReferenceOnTheTurtlebotPlan) {
    const fs::path bench = fs::path(PLANSIM_SHARED_DIR) / "benchmarks";
    if (!fs::is_directory(bench)) GTEST_SKIP() << bench << " is absent";
    const Result r = run({"validate", (bench / "rosplan-turtlebot/domain.pddl").string(),
                          (bench / "rosplan-turtlebot/p01.pddl").string(),
                          (bench / "plans/rosplan-turtlebot/p01.0.plan").string()});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.first_line(), "valid makespan=15.011");  // verdicts.tsv
}

// --- generate ------------------------------------------------------------------

TEST_F(Cli, GenerateAppliesUpdatesInOrder) {
    const Result r =
        run({"generate", kPaperDomain, kPaperProblem,
             "(remove-fact (robot_at kenny wp0)) (add-fact (robot_at kenny wp1))",
             "(add-fact (notified wp1))", "(add-instance wp6 waypoint)", "(add-goal (notified wp6))"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("wp5 wp6 - waypoint"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(robot_at kenny wp1)"), std::string::npos);
    EXPECT_EQ(r.out.find("(robot_at kenny wp0)"), std::string::npos);
    EXPECT_NE(r.out.find("(notified wp6)"), std::string::npos);
    // (notified wp1) holds now: no longer an open goal, but a fact of the init.
    const auto goal = r.out.find("(:goal");
    ASSERT_NE(goal, std::string::npos);
    EXPECT_EQ(r.out.find("(notified wp1)", goal), std::string::npos) << r.out;
    // The generated problem reads back with the domain.
    EXPECT_EQ(run({"check", kPaperDomain, write("generated.pddl", r.out)}).code, 0);
    // --all-goals keeps the achieved goal.
    const Result all =
        run({"generate", "--all-goals", kPaperDomain, kPaperProblem, "(add-fact (notified wp1))"});
    ASSERT_EQ(all.code, 0) << all.err;
    EXPECT_NE(all.out.find("(notified wp1)", all.out.find("(:goal")), std::string::npos) << all.out;
}

TEST_F(Cli, GenerateWithoutUpdatesReproducesTheProblem) {
    const Result r = run({"generate", "--all-goals", kDistanceDomain, kDistanceProblem});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string generated = write("generated.pddl", r.out);
    EXPECT_EQ(run({"check", kDistanceDomain, generated}).code, 0);
    // The same facts, fluents and goals (the generator may order them otherwise).
    const std::string original = run({"print", kDistanceProblem}).out;
    const std::string printed = run({"print", generated, "--domain", kDistanceDomain}).out;
    auto count = [](const std::string& text, const std::string& what) {
        std::size_t n = 0;
        for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
        return n;
    };
    for (const char* what :
         {"(connected ", "(= (distance ", "(= (speed kenny) 0.2)", "(robot_at kenny wp0)", "(notified ",
          "wp0 wp1 wp2 wp3 wp4 wp5 - waypoint", "(:metric minimize (total-time))"})
        EXPECT_EQ(count(printed, what), count(original, what)) << what << "\n" << printed;
}

TEST_F(Cli, GenerateRejectsUpdatesThatDoNotFit) {
    const std::vector<std::pair<std::string, std::string>> cases{
        {"(add-fact (robot_at kenny wp9))", "update 1:1:27: "},  // unknown object
        {"(add-fact (robot_at wp1 kenny))", "update 1:1:21: "},  // wrong type
        {"(add-fact (robot_at kenny wp1)", "update 1:1:1: "},    // unbalanced
        {"(frob)", "update 1:1:2: "},                            // unknown update
        {"(add-instance wp1 waypoint)", "update 1:1:1: "},       // duplicate
        {"(add-goal (and (notified wp1) (notified wp7)))", "update 1:1:41: "},
        {"(set-fluent (speed kenny) 1)", "update 1:1:"},  // no such function here
        {"(add-fact)", "update 1:1:1: "},                 // arity of the update
    };
    for (const auto& [update, prefix] : cases) {
        const Result r = run({"generate", kPaperDomain, kPaperProblem, update});
        EXPECT_EQ(r.code, 1) << update << ": " << r.err;
        EXPECT_EQ(r.out, "") << update;
        EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << update << ": " << r.err;
    }
    // The error names the argument it is in.
    const Result r =
        run({"generate", kPaperDomain, kPaperProblem, "(add-fact (visited wp1))", "(add-fact (x))"});
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err.rfind("update 2:1:", 0), 0u) << r.err;
}

TEST_F(Cli, GenerateExitsTwoOnAnUnusableModel) {
    const std::string bad = write("bad.pddl", "(define (domain x)\n  (:predicates (p ?a - foo)))\n");
    const Result r = run({"generate", bad, kPaperProblem});
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(located(r.err, bad));
}

// --- usage -----------------------------------------------------------------------

TEST_F(Cli, HelpForEverySubcommand) {
    Result r = run({"--help"});
    EXPECT_EQ(r.code, 0);
    for (const char* sub : {"check", "print", "validate", "generate"}) {
        EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
        const Result s = run({sub, "--help"});
        EXPECT_EQ(s.code, 0) << sub;
        EXPECT_NE(s.out.find("Usage"), std::string::npos) << sub << ": " << s.out;
        EXPECT_NE(s.out.find("Exit"), std::string::npos) << sub << " --help must give its exit codes";
    }
}

TEST_F(Cli, UsageErrorsExitTwo) {
    for (const auto& args : std::vector<std::vector<std::string>>{
             {},
             {"frobnicate"},
             {"frobnicate", "--help"},
             {"check"},
             {"print"},
             {"validate", kPaperDomain, kPaperProblem},
             {"generate", kPaperDomain},
             {"check", "--no-such-flag", kPaperDomain},
             {"validate", "--tolerance", "-1", kPaperDomain, kPaperProblem, kScenario + "problem.plan"}}) {
        const Result r = run(args);
        EXPECT_EQ(r.code, 2) << (args.empty() ? "(none)" : args[0]);
        EXPECT_NE(r.err, "");
    }
}
