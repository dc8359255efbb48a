#include "planning/knowledge/problem_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "knowledge_test_support.hpp"
#include "planning/knowledge/model_update.hpp"
#include "planning/pddl/error.hpp"
#include "planning/pddl/printer.hpp"

namespace plansim::knowledge {
namespace {

using namespace test_support;
using pddl::Atom;
using pddl::Condition;
using pddl::Problem;

// What a planner sees of a problem, order aside: the objects (with the
// domain's constants), the initial facts and fluents, the timed literals, the
// goal conjuncts and the metric.
struct Meaning {
    std::set<std::pair<Name, std::vector<Name>>> objects;
    std::set<Atom> init;
    std::map<Atom, double> fluents;
    std::multiset<std::tuple<double, Atom, bool>> timed;
    std::vector<Condition> goals;
    std::optional<pddl::Metric> metric;
    bool operator==(const Meaning&) const = default;
};

Meaning meaning(const pddl::Domain& d, const Problem& p) {
    Meaning m;
    for (const auto& o : state::universe(d, p)) m.objects.insert({o.name, o.types});
    m.init.insert(p.init.begin(), p.init.end());
    for (const auto& f : p.init_fluents) m.fluents[f.head] = f.value;
    for (const auto& t : p.timed_literals) m.timed.insert({t.time, t.atom, t.positive});
    m.goals = detail::conjuncts(p.goal);
    m.metric = p.metric;
    return m;
}

Problem reparse(const pddl::Domain& d, const std::string& text) {
    try {
        return pddl::parse_problem(text, "generated.pddl", d);
    } catch (const pddl::PddlError& e) {
        ADD_FAILURE() << e.what() << "\n" << text;
        throw;
    }
}

class ProblemGeneratorTest : public ::testing::Test {
protected:
    ProblemGeneratorTest() : domain(inline_domain()), kb(domain, inline_problem(domain)), gen(kb) {}
    pddl::Domain domain;
    KnowledgeBase kb;
    ProblemGenerator gen;
};

TEST_F(ProblemGeneratorTest, WritesObjectsInitOpenGoalsAndMetric) {
    const Problem p = gen.generate();
    EXPECT_EQ(p.name, "mission");
    EXPECT_EQ(p.domain_name, "rover");
    // Grouped by type, in the domain's order of types (waypoint, room, ...).
    std::vector<Name> order;
    for (const auto& o : p.objects) order.push_back(o.name);
    EXPECT_EQ(order, (std::vector<Name>{"wp1", "wp2", "lab", "kenny"}));
    const state::State s = kb.state();
    EXPECT_EQ(std::set<Atom>(p.init.begin(), p.init.end()), s.facts);
    EXPECT_EQ(p.init_fluents.size(), s.fluents.size());
    ASSERT_EQ(p.goal.kind, Condition::Kind::And);
    ASSERT_EQ(p.goal.children.size(), 2u);  // (visited base) holds already
    EXPECT_EQ(pddl::to_pddl(p.goal.children[0]), "(notified wp1)");
    EXPECT_EQ(p.metric, kb.metric());
    EXPECT_EQ(p.timed_literals, kb.timed_knowledge());
    EXPECT_TRUE(p.requirements.empty());  // the domain declares what it needs
}

TEST_F(ProblemGeneratorTest, TextParsesBackToTheSameProblem) {
    const std::string text = gen.generate_text();
    EXPECT_NE(text.find("(define (problem mission)"), std::string::npos) << text;
    const Problem back = reparse(domain, text);
    EXPECT_EQ(meaning(domain, back), meaning(domain, gen.generate()));
    GeneratorOptions all;
    all.open_goals_only = false;
    EXPECT_EQ(meaning(domain, reparse(domain, gen.generate_text(all))), meaning(domain, kb.problem()));
}

TEST_F(ProblemGeneratorTest, FollowsUpdates) {
    kb.add_instance("wp3", "waypoint");
    kb.add_fact("(connected wp2 wp3)");
    kb.add_fact("(notified wp1)");
    kb.add_goal("(visited wp3)");
    kb.set_fluent(Atom{"battery", {{"kenny"}}}, 12.25);
    kb.remove_metric();
    const Problem p = reparse(domain, gen.generate_text());
    EXPECT_TRUE(p.find_object("wp3"));
    EXPECT_EQ(meaning(domain, p).goals.size(), 2u);  // notified lab, visited wp3
    EXPECT_FALSE(p.metric);
    EXPECT_EQ(meaning(domain, p).fluents.at(Atom{"battery", {{"kenny"}}}), 12.25);
}

TEST_F(ProblemGeneratorTest, AllGoalsAchievedGivesTheEmptyConjunction) {
    kb.update_array(
        {Update::add_fact(atom("notified", {"wp1"})), Update::add_fact(atom("notified", {"lab"}))});
    const Problem p = gen.generate();
    EXPECT_TRUE(p.goal.is_true());
    const std::string text = pddl::to_pddl(p);
    EXPECT_NE(text.find("(:goal (and))"), std::string::npos) << text;
    EXPECT_TRUE(reparse(domain, text).goal.is_true());
}

TEST_F(ProblemGeneratorTest, NowAppliesPastTimedLiteralsAndRetimesTheRest) {
    GeneratorOptions at60;
    at60.now = 60;
    const Problem p = reparse(domain, gen.generate_text(at60));
    const Atom door = atom("door_open", {"lab"});
    EXPECT_TRUE(std::count(p.init.begin(), p.init.end(), door));  // (at 50 ...) has happened
    ASSERT_EQ(p.timed_literals.size(), 1u);
    EXPECT_DOUBLE_EQ(p.timed_literals[0].time, 40.0);
    EXPECT_FALSE(p.timed_literals[0].positive);

    at60.now = 150;  // both have happened: the door opened, then closed
    const Problem later = gen.generate(at60);
    EXPECT_FALSE(std::count(later.init.begin(), later.init.end(), door));
    EXPECT_TRUE(later.timed_literals.empty());

    at60.now = 0;  // nothing has happened yet
    EXPECT_EQ(gen.generate(at60).timed_literals, kb.timed_knowledge());
}

TEST_F(ProblemGeneratorTest, TimedLiteralsCanAchieveGoals) {
    kb.add_goal("(door_open lab)");
    GeneratorOptions before, after;
    before.now = 10;
    after.now = 55;
    EXPECT_EQ(detail::conjuncts(gen.generate(before).goal).size(), 3u);
    EXPECT_EQ(detail::conjuncts(gen.generate(after).goal).size(), 2u);
}

TEST_F(ProblemGeneratorTest, ProblemNameOption) {
    GeneratorOptions o;
    o.problem_name = "replan_3";
    EXPECT_EQ(reparse(domain, gen.generate_text(o)).name, "replan_3");
}

TEST(ProblemGenerator, AddsTheTimedLiteralsRequirementWhenTheDomainLacksIt) {
    std::string text = kDomain;
    const std::string req = " :timed-initial-literals";
    text.erase(text.find(req), req.size());
    const pddl::Domain d = pddl::parse_domain(text, "rover.pddl");
    KnowledgeBase kb(d, pddl::parse_problem(kProblem, "mission.pddl", d));
    const Problem p = ProblemGenerator(kb).generate();
    EXPECT_EQ(p.requirements, std::vector<Name>{"timed-initial-literals"});
    const std::string out = pddl::to_pddl(p);
    EXPECT_NE(out.find(":timed-initial-literals"), std::string::npos) << out;
    EXPECT_EQ(meaning(d, reparse(d, out)), meaning(d, p));
    GeneratorOptions past;
    past.now = 200;  // no timed literal left: nothing to declare
    EXPECT_TRUE(ProblemGenerator(kb).generate(past).requirements.empty());
}

// KB -> problem -> text -> parse must give back the source problem's meaning.
void expect_round_trip(const pddl::Domain& d, const Problem& source) {
    KnowledgeBase kb(d, source);
    GeneratorOptions all;
    all.open_goals_only = false;
    const ProblemGenerator gen(kb);
    const Problem back = reparse(d, gen.generate_text(all));
    EXPECT_EQ(meaning(d, back), meaning(d, source));
    EXPECT_EQ(back.name, source.name);
    // The open-goals form is a problem the tools take too.
    const Problem open = reparse(d, gen.generate_text());
    EXPECT_LE(detail::conjuncts(open.goal).size(), detail::conjuncts(source.goal).size());
    // And it loads again into a knowledge base that says the same.
    KnowledgeBase again(d, back);
    EXPECT_EQ(again.state(), kb.state());
    EXPECT_EQ(again.goals(), kb.goals());
}

TEST(ProblemGeneratorFiles, ExamReminderRoundTrips) {
    const auto dir = exam_reminder_dir();
    if (!std::filesystem::exists(dir / "domain.pddl")) GTEST_SKIP() << "no " << dir;
    for (const auto& [domain, problem] :
         {std::pair{"domain.pddl", "problem.pddl"}, {"domain_distance.pddl", "problem_distance.pddl"}}) {
        if (!std::filesystem::exists(dir / problem)) continue;
        SCOPED_TRACE(problem);
        const pddl::Domain d = pddl::read_domain_file((dir / domain).string());
        expect_round_trip(d, pddl::read_problem_file((dir / problem).string(), d));
    }
}

TEST(ProblemGeneratorFiles, EveryBenchmarkP01ToP05RoundTrips) {
    const auto root = benchmarks_dir();
    if (!std::filesystem::exists(root)) GTEST_SKIP() << "no " << root;
    int checked = 0;
    std::vector<std::filesystem::path> dirs;
    for (const auto& entry : std::filesystem::directory_iterator(root))
        if (entry.is_directory()) dirs.push_back(entry.path());
    std::sort(dirs.begin(), dirs.end());
    for (const auto& dir : dirs)
        for (int n = 1; n <= 5; ++n) {
            const auto problem = benchmark_problem(dir, n);
            if (!std::filesystem::exists(problem)) continue;
            SCOPED_TRACE(problem.string());
            const pddl::Domain d = pddl::read_domain_file(benchmark_domain(dir, n).string());
            expect_round_trip(d, pddl::read_problem_file(problem.string(), d));
            ++checked;
        }
    EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace plansim::knowledge
