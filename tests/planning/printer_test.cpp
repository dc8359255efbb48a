// The printer: exact text of the small forms, and the round trip
// parse(print(parse(x))) == parse(x) on inline models and on every benchmark.
#include "planning/pddl/printer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "planning/pddl/error.hpp"
#include "planning/pddl/parser.hpp"

namespace plansim::pddl {
namespace {

namespace fs = std::filesystem;

TEST(Printer, NumbersAreShortestAndReadBack) {
    EXPECT_EQ(format_number(10), "10");
    EXPECT_EQ(format_number(0.1), "0.1");
    EXPECT_EQ(format_number(2.5), "2.5");
    EXPECT_EQ(format_number(-3), "-3");
    EXPECT_EQ(format_number(0.001), "0.001");
    EXPECT_EQ(format_number(1e20), "100000000000000000000");
    EXPECT_EQ(format_number(36.002), "36.002");
    std::mt19937_64 bits(7);
    for (int i = 0; i < 20000; ++i) {
        const uint64_t b = bits();
        double v = 0;
        std::memcpy(&v, &b, sizeof v);
        if (!std::isfinite(v)) continue;
        double back = 0;
        ASSERT_TRUE(parse_number(format_number(v), back)) << format_number(v);
        ASSERT_EQ(back, v) << format_number(v);
    }
}

TEST(Printer, SmallForms) {
    EXPECT_EQ(to_pddl(Atom{"robot_at", {{"kenny"}, {"wp0"}}}), "(robot_at kenny wp0)");
    EXPECT_EQ(to_pddl(Atom{"busy", {}}), "(busy)");
    EXPECT_EQ(to_pddl(std::vector<TypedName>{{"?a", {"waypoint"}}, {"?b", {"waypoint"}}, {"?r", {"robot"}}}),
              "?a ?b - waypoint ?r - robot");
    // An untyped name followed by typed ones needs its "- object".
    EXPECT_EQ(to_pddl(std::vector<TypedName>{{"?x", {"object"}}, {"?y", {"t"}}}), "?x - object ?y - t");
    EXPECT_EQ(to_pddl(std::vector<TypedName>{{"?x", {"object"}}, {"?y", {"object"}}}), "?x ?y");
    EXPECT_EQ(to_pddl(std::vector<TypedName>{{"?x", {"a", "b"}}}), "?x - (either a b)");
    NumericExpr e{
        NumericExpr::Kind::Divide,
        0,
        {},
        {NumericExpr::fluent({"distance", {{"?from"}, {"?to"}}}), NumericExpr::fluent({"speed", {{"?v"}}})}};
    EXPECT_EQ(to_pddl(e), "(/ (distance ?from ?to) (speed ?v))");
    EXPECT_EQ(to_pddl(NumericExpr{NumericExpr::Kind::Negate, 0, {}, {NumericExpr::number(2)}}), "(- 2)");
    EXPECT_EQ(to_pddl(NumericExpr{NumericExpr::Kind::Duration, 0, {}, {}}), "?duration");
    EXPECT_EQ(to_pddl(TimedLiteral{10.5, {"open", {{"d1"}}}, false}), "(at 10.5 (not (open d1)))");
    EXPECT_EQ(to_pddl(DurationConstraint{Comparison::LessEqual, NumericExpr::number(5), TimeSpec::AtStart}),
              "(at start (<= ?duration 5))");
}

const char* kFeatures = R"(
(define (domain features)
  (:requirements :typing :adl :fluents :durative-actions :duration-inequalities :timed-initial-literals)
  (:types truck car - vehicle hybrid - (either car boat) boat place)
  (:constants depot - place ferry - (either boat vehicle))
  (:predicates (at ?v - (either vehicle boat) ?p - place) (road ?a ?b - place) (open ?p - place) (busy))
  (:functions (fuel ?v - vehicle) (dist ?a ?b - place) (total) - number)
  (:action refuel :parameters (?t - truck ?p - place)
    :precondition (and (at ?t ?p) (not (busy)) (or (= ?p depot) (open ?p))
                       (imply (busy) (open ?p)) (exists (?c - car) (at ?c ?p)) (< (fuel ?t) 10))
    :effect (and (assign (fuel ?t) 10) (increase (total) (+ 1 2 (fuel ?t))) (scale-up (total) 1.5)
                 (forall (?c - car) (when (at ?c ?p) (not (at ?c ?p))))))
  (:durative-action drive :parameters (?v - vehicle ?a ?b - place)
    :duration (and (>= ?duration (/ (dist ?a ?b) 2)) (<= ?duration (* (dist ?a ?b) (- 3))))
    :condition (and (at start (at ?v ?a)) (over all (road ?a ?b)) (at end (not (busy)))
                    (forall (?p - place) (at start (or (open ?p) (= ?p ?a)))))
    :effect (and (at start (not (at ?v ?a))) (at end (at ?v ?b))
                 (at end (decrease (fuel ?v) (* 0.1 ?duration)))
                 (when (at start (open ?a)) (at end (busy)))
                 (forall (?p - place) (at end (when (road ?a ?p) (open ?p))))))
  (:durative-action wait :parameters () :duration (at end (= ?duration 2)) :condition ()
    :effect (at start (busy))))
)";

const char* kFeaturesProblem = R"(
(define (problem features-1) (:domain features) (:requirements :typing)
  (:objects t1 - truck c1 c2 - car a b - place k - (either car boat) depot - place)
  (:init (at t1 a) (road a b) (= (fuel t1) 3.25) (= (dist a b) 10) (= (total) 0)
         (at 0.5 (open a)) (at 100 (not (open a))))
  (:goal (and (at t1 b) (not (busy)) (forall (?c - car) (or (at ?c a) (at ?c b)))))
  (:metric minimize (+ (* 2 (total-time)) (total))))
)";

TEST(Printer, RoundTripsEveryFeature) {
    const Domain d = parse_domain(kFeatures, "features.pddl");
    const std::string printed = to_pddl(d);
    const Domain again = parse_domain(printed, "printed");
    EXPECT_EQ(again, d) << printed;
    EXPECT_EQ(to_pddl(again), printed);
    const Problem p = parse_problem(kFeaturesProblem, "features-1.pddl", d);
    const std::string printed_problem = to_pddl(p);
    EXPECT_EQ(parse_problem(printed_problem, "printed", again), p) << printed_problem;
}

TEST(Printer, WholeModelsAreIndented) {
    const Domain d = parse_domain(kFeatures, "features.pddl");
    const std::string text = to_pddl(d);
    EXPECT_NE(text.find("(define (domain features)\n  (:requirements :typing :adl"), std::string::npos)
        << text;
    EXPECT_NE(text.find("\n  (:durative-action drive\n    :parameters (?v - vehicle ?a ?b - place)\n"
                        "    :duration (and (>= ?duration (/ (dist ?a ?b) 2))"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("    :condition (and\n      (at start (at ?v ?a))\n      (over all (road ?a ?b))"),
              std::string::npos)
        << text;
    const Problem p = parse_problem(kFeaturesProblem, "p", d);
    const std::string problem = to_pddl(p);
    EXPECT_NE(problem.find("  (:init\n    (at t1 a)\n"), std::string::npos) << problem;
    EXPECT_NE(problem.find("    (at 0.5 (open a))\n"), std::string::npos) << problem;
    EXPECT_NE(problem.find("  (:metric minimize (+ (* 2 (total-time)) (total)))\n"), std::string::npos)
        << problem;
    // One-line forms for messages.
    EXPECT_EQ(to_pddl(d.durative_actions.at(0).condition.children.at(1)), "(over all (road ?a ?b))");
    EXPECT_EQ(to_pddl(d.actions.at(0).effect.children.at(3)),
              "(forall (?c - car) (when (at ?c ?p) (not (at ?c ?p))))");
}

// ---------------------------------------------------------------------------
// Every domain and problem of the benchmark collection and of pddl/.

struct CorpusCase {
    std::string name;     // for the test's name
    std::string domain;   // path
    std::string problem;  // path, or "" for a domain no problem uses
};

// What gtest shows for a case: its files, not its bytes.
void PrintTo(const CorpusCase& c, std::ostream* os) { *os << c.domain << " " << c.problem; }

std::string test_name(const std::string& s) {
    std::string out;
    for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return out;
}

// The domain of a problem: domain-pNN.pddl beside pNN.pddl when there is one,
// domainX.pddl for problemX.pddl, else the folder's domain.pddl.
std::string domain_for(const fs::path& problem) {
    const std::string name = problem.filename().string();
    const fs::path dir = problem.parent_path();
    if (fs::exists(dir / ("domain-" + name))) return (dir / ("domain-" + name)).string();
    if (name.rfind("problem", 0) == 0 && fs::exists(dir / ("domain" + name.substr(7))))
        return (dir / ("domain" + name.substr(7))).string();
    return fs::exists(dir / "domain.pddl") ? (dir / "domain.pddl").string() : "";
}

void collect(const fs::path& root, const std::string& label, std::vector<CorpusCase>& out) {
    std::error_code ec;
    if (!fs::is_directory(root, ec)) return;
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(root, ec))
        if (e.is_directory()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& dir : dirs) {
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(dir, ec))
            if (e.path().extension() == ".pddl") files.push_back(e.path());
        std::sort(files.begin(), files.end());
        std::vector<std::string> used;
        for (const fs::path& f : files) {
            const std::string name = f.filename().string();
            if (name.rfind("domain", 0) == 0 || name[0] != 'p') continue;
            const std::string domain = domain_for(f);
            if (domain.empty()) continue;
            used.push_back(domain);
            out.push_back({test_name(label + "_" + dir.filename().string() + "_" + f.stem().string()), domain,
                           f.string()});
        }
        for (const fs::path& f : files)
            if (f.filename().string().rfind("domain", 0) == 0 &&
                std::find(used.begin(), used.end(), f.string()) == used.end())
                out.push_back({test_name(label + "_" + dir.filename().string() + "_" + f.stem().string()),
                               f.string(), ""});
    }
}

const std::string kBenchmarks = std::string(PLANSIM_SHARED_DIR) + "/benchmarks";

std::vector<CorpusCase> corpus() {
    std::vector<CorpusCase> cases;
    collect(kBenchmarks, "bench", cases);
    collect(std::string(PLANSIM_SOURCE_DIR) + "/pddl", "pddl", cases);
    return cases;
}

class RoundTrip : public testing::TestWithParam<CorpusCase> {};

TEST_P(RoundTrip, ParsePrintParseGivesTheSameModel) {
    const CorpusCase& c = GetParam();
    try {
        const Domain d = read_domain_file(c.domain);
        const std::string printed = to_pddl(d);
        const Domain again = parse_domain(printed, c.domain + " (printed)");
        ASSERT_EQ(again, d) << printed;
        EXPECT_EQ(to_pddl(again), printed);
        if (c.problem.empty()) return;
        const Problem p = read_problem_file(c.problem, d);
        const std::string printed_problem = to_pddl(p);
        const Problem p_again = parse_problem(printed_problem, c.problem + " (printed)", again);
        ASSERT_EQ(p_again, p) << printed_problem;
        EXPECT_EQ(to_pddl(p_again), printed_problem);
    } catch (const PddlError& e) {
        FAIL() << e.what();
    }
}

INSTANTIATE_TEST_SUITE_P(Corpus, RoundTrip, testing::ValuesIn(corpus()),
                         [](const testing::TestParamInfo<CorpusCase>& info) { return info.param.name; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RoundTrip);

TEST(RoundTripCorpus, CoversTheBenchmarkCollection) {
    std::error_code ec;
    if (!fs::is_directory(kBenchmarks, ec)) GTEST_SKIP() << "no " << kBenchmarks;
    std::vector<CorpusCase> bench;
    collect(kBenchmarks, "bench", bench);
    EXPECT_GE(bench.size(), 600u);
}

}  // namespace
}  // namespace plansim::pddl
