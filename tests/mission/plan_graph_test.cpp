// The esterel plan graph of real plans: nodes, duration, causal and
// interference edges, and the JSON and DOT exports.
#include "server/mission/plan_graph.hpp"

#include <gtest/gtest.h>

#include "planning/pddl/model.hpp"
#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"

namespace plansim::mission {
namespace {

using pddl::Model;

Model exam_distance() {
    const std::string dir = std::string(PLANSIM_SOURCE_DIR) + "/pddl/exam_reminder/";
    return pddl::load_model_files(dir + "domain_distance.pddl", dir + "problem_distance.pddl");
}

const PlanEdge* find_edge(const PlanGraph& g, std::size_t from, std::size_t to) {
    for (const PlanEdge& e : g.edges())
        if (e.from == from && e.to == to) return &e;
    return nullptr;
}

TEST(PlanGraph, StartAndEndNodesWithDurationEdges) {
    const Model m = exam_distance();
    const plan::Plan plan = plan::parse_plan(
        "0.000: (goto_waypoint kenny wp0 wp1)  [70.000]\n"
        "70.001: (notify_waypoint kenny wp1)  [20.000]\n",
        "plan");
    const PlanGraph g(m.domain, m.problem, plan);
    ASSERT_EQ(g.nodes().size(), 4u);
    EXPECT_EQ(g.nodes()[1].kind, PlanNode::Kind::end);
    EXPECT_DOUBLE_EQ(g.nodes()[1].time, 70.0);
    const PlanEdge* d = find_edge(g, 0, 1);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->kind, PlanEdge::Kind::duration);
    EXPECT_DOUBLE_EQ(d->lower, 70.0);
    EXPECT_DOUBLE_EQ(d->upper, 70.0);
    // The notification needs the robot where the drive's end puts it.
    const PlanEdge* c = find_edge(g, PlanGraph::end_node(0), PlanGraph::start_node(1));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->kind, PlanEdge::Kind::causal);
    EXPECT_TRUE(c->reason == "(robot_at kenny wp1)" || c->reason == "(visited wp1)") << c->reason;
    EXPECT_EQ(g.predecessors(PlanGraph::start_node(1)), std::vector<std::size_t>{PlanGraph::end_node(0)});
    EXPECT_TRUE(g.predecessors(PlanGraph::start_node(0)).empty());
}

TEST(PlanGraph, InterferenceKeepsAnInvariantBeforeWhatBreaksIt) {
    const Model m = exam_distance();
    // Leaving wp1 deletes (robot_at kenny wp1), which the notification needs over all.
    const plan::Plan plan = plan::parse_plan(
        "0.000: (goto_waypoint kenny wp0 wp1)  [70.000]\n"
        "70.001: (notify_waypoint kenny wp1)  [20.000]\n"
        "90.002: (goto_waypoint kenny wp1 wp2)  [60.000]\n",
        "plan");
    const PlanGraph g(m.domain, m.problem, plan);
    const PlanEdge* e = find_edge(g, PlanGraph::end_node(1), PlanGraph::start_node(2));
    ASSERT_TRUE(e);
    EXPECT_EQ(e->kind, PlanEdge::Kind::interference);
    EXPECT_EQ(e->reason, "(robot_at kenny wp1)");
}

TEST(PlanGraph, ADestroyerAtTheInvariantsVeryEndStillWaitsForIt) {
    const Model m = exam_distance();
    // The planner may start the next drive exactly when the notification ends.
    const plan::Plan plan = plan::parse_plan(
        "0.000: (goto_waypoint kenny wp0 wp1)  [70.000]\n"
        "70.001: (notify_waypoint kenny wp1)  [20.000]\n"
        "90.001: (goto_waypoint kenny wp1 wp2)  [60.000]\n",
        "plan");
    const PlanGraph g(m.domain, m.problem, plan);
    const PlanEdge* e = find_edge(g, PlanGraph::end_node(1), PlanGraph::start_node(2));
    ASSERT_TRUE(e);
    EXPECT_EQ(e->kind, PlanEdge::Kind::interference);
}

TEST(PlanGraph, ExportsJsonAndDot) {
    const Model m = exam_distance();
    const plan::Plan plan = plan::parse_plan(
        "0.000: (goto_waypoint kenny wp0 wp5)  [70.000]\n"
        "70.001: (notify_waypoint kenny wp5)  [20.000]\n",
        "plan");
    const PlanGraph g(m.domain, m.problem, plan);
    const nlohmann::json j = g.to_json();
    EXPECT_EQ(j["nodes"].size(), 4u);
    EXPECT_EQ(j["nodes"][2]["action"], "(notify_waypoint kenny wp5)");
    EXPECT_EQ(j["edges"][0]["kind"], "duration");
    bool causal_unbounded = false;
    for (const auto& e : j["edges"])
        if (e["kind"] == "causal") causal_unbounded = e["upper"].is_null();
    EXPECT_TRUE(causal_unbounded);
    const std::string dot = g.to_dot();
    EXPECT_EQ(dot.rfind("digraph plan {", 0), 0u);
    EXPECT_NE(dot.find("n1 -> n2"), std::string::npos) << dot;
    EXPECT_NE(dot.find("start (goto_waypoint kenny wp0 wp5)"), std::string::npos);
}

TEST(PlanGraph, UnknownOperatorIsAnError) {
    const Model m = exam_distance();
    const plan::Plan plan = plan::parse_plan("0.000: (fly kenny wp0)  [1.000]\n", "plan");
    EXPECT_THROW(PlanGraph(m.domain, m.problem, plan), std::invalid_argument);
}

TEST(PlanGraph, ConcurrentActionsOfABenchmarkHaveNoFalseOrdering) {
    // Two independent actions at one time: no edge between them.
    const pddl::Domain domain = pddl::parse_domain(R"(
      (define (domain two) (:requirements :durative-actions :typing)
        (:types r)
        (:predicates (ready ?x - r) (done ?x - r))
        (:durative-action work :parameters (?x - r) :duration (= ?duration 5)
          :condition (at start (ready ?x)) :effect (at end (done ?x)))))",
                                                   "two");
    const pddl::Problem problem = pddl::parse_problem(R"(
      (define (problem p) (:domain two) (:objects a b - r)
        (:init (ready a) (ready b)) (:goal (and (done a) (done b)))))",
                                                      "p", domain);
    const plan::Plan plan = plan::parse_plan("0.000: (work a)  [5.000]\n0.000: (work b)  [5.000]\n", "plan");
    const PlanGraph g(domain, problem, plan);
    EXPECT_EQ(g.edges().size(), 2u);  // the two duration edges
}

}  // namespace
}  // namespace plansim::mission
