// A plan as the Dispatcher runs it: ROSPlan's partial-order ("esterel") plan
// graph. Every step has a start node and an end node (an instantaneous action
// too, with a zero-length duration edge); edges say which node must happen
// before which, with bounds on the time between them:
//   - duration:     start -> end of one action, [planned duration, planned duration];
//   - causal:       the node that made a condition true (or false, for a negative
//                   one) -> the node that needs it, [0, inf);
//   - interference: a node that needs, adds or reads something -> a later node
//                   that destroys or rewrites it, [0, inf), so they keep their order.
// The edges come from the plan replayed from its problem's initial state, so
// conditional effects count as they really happen.
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning/pddl/ast.hpp"
#include "planning/plan/plan.hpp"

namespace plansim::mission {

struct PlanNode {
    enum class Kind { start, end };
    std::size_t id = 0;  // 2*step for the start, 2*step+1 for the end
    Kind kind = Kind::start;
    std::size_t step = 0;  // index into the plan's steps
    double time = 0;       // planned, relative to the plan's start
    std::string action;    // "(goto_waypoint kenny wp0 wp1)"
};

struct PlanEdge {
    enum class Kind { duration, causal, interference };
    std::size_t from = 0, to = 0;
    Kind kind = Kind::causal;
    double lower = 0;
    double upper = std::numeric_limits<double>::infinity();
    std::string reason;  // the fact or fluent behind a causal or interference edge
};

class PlanGraph {
public:
    // Throws std::invalid_argument when a step names an unknown operator.
    PlanGraph(const pddl::Domain& domain, const pddl::Problem& problem, const plan::Plan& plan);

    const std::vector<PlanNode>& nodes() const { return nodes_; }
    const std::vector<PlanEdge>& edges() const { return edges_; }
    static std::size_t start_node(std::size_t step) { return 2 * step; }
    static std::size_t end_node(std::size_t step) { return 2 * step + 1; }
    // The nodes with an edge into `node`.
    std::vector<std::size_t> predecessors(std::size_t node) const;
    // The step whose effect makes `fact` true last in the plan (a goal's
    // achiever); none when no step adds it.
    std::optional<std::size_t> achiever(const pddl::Atom& fact) const;

    nlohmann::json to_json() const;
    std::string to_dot() const;  // Graphviz

private:
    void add_edge(PlanEdge edge);

    std::vector<PlanNode> nodes_;
    std::vector<PlanEdge> edges_;
    std::map<pddl::Atom, std::size_t> last_adder_;  // fact -> the node that last made it true
};

std::string_view to_string(PlanEdge::Kind kind);

}  // namespace plansim::mission
