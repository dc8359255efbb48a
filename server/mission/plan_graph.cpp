#include "server/mission/plan_graph.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "planning/pddl/printer.hpp"
#include "server/mission/ground_action.hpp"

namespace plansim::mission {
namespace {

using pddl::TimeSpec;

// Two happenings of a valid plan are at least 0.001 s apart when they interact.
constexpr double kSameTime = 1e-6;

struct Replayed {
    Footprint at;        // the node's own time point
    Footprint over_all;  // start nodes: the action's invariant
};

template <class Set>
const pddl::Atom* first_common(const Set& a, const Set& b) {
    for (const auto& x : a)
        if (b.count(x)) return &x;
    return nullptr;
}

std::string number(double d) {
    if (std::isinf(d)) return "inf";
    return pddl::format_number(d);
}

}  // namespace

std::string_view to_string(PlanEdge::Kind kind) {
    switch (kind) {
        case PlanEdge::Kind::duration: return "duration";
        case PlanEdge::Kind::causal: return "causal";
        case PlanEdge::Kind::interference: return "interference";
    }
    return "?";
}

PlanGraph::PlanGraph(const pddl::Domain& domain, const pddl::Problem& problem, const plan::Plan& plan) {
    std::vector<GroundAction> actions;
    for (size_t i = 0; i < plan.steps.size(); ++i) {
        const plan::PlanStep& step = plan.steps[i];
        actions.emplace_back(domain, step);
        const std::string text = actions.back().text();
        nodes_.push_back({start_node(i), PlanNode::Kind::start, i, step.time, text});
        nodes_.push_back({end_node(i), PlanNode::Kind::end, i, step.time + actions.back().duration(), text});
        add_edge({start_node(i), end_node(i), PlanEdge::Kind::duration, actions.back().duration(),
                  actions.back().duration(), ""});
    }

    // Replay the plan in time order (ends before starts at one time) to learn
    // what each node really does.
    std::vector<size_t> order(nodes_.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        if (std::abs(nodes_[a].time - nodes_[b].time) > kSameTime) return nodes_[a].time < nodes_[b].time;
        return nodes_[a].kind == PlanNode::Kind::end && nodes_[b].kind == PlanNode::Kind::start;
    });
    const std::vector<pddl::TypedName> objects = state::universe(domain, problem);
    const state::Evaluator evaluator(domain, objects);
    state::State s = state::initial_state(problem);
    std::vector<state::State> start_states(plan.steps.size());
    std::vector<Replayed> replayed(nodes_.size());
    for (size_t id : order) {
        const PlanNode& n = nodes_[id];
        const GroundAction& a = actions[n.step];
        const TimeSpec t = n.kind == PlanNode::Kind::start ? TimeSpec::AtStart : TimeSpec::AtEnd;
        if (t == TimeSpec::AtStart) start_states[n.step] = s;
        state::Changes changes;
        try {
            changes = a.effects(evaluator, s, t, &start_states[n.step]);
            state::apply(changes, s);
        } catch (const state::EvalError&) {
            changes = {};  // an invalid plan: the graph keeps the edges it can know
        }
        replayed[id].at = a.footprint(t, changes);
        for (const pddl::Atom& d : changes.deletes) last_adder_.erase(d);
        for (const pddl::Atom& add : changes.adds) last_adder_[add] = id;
        if (t == TimeSpec::AtStart) replayed[id].over_all = a.footprint(TimeSpec::OverAll, {});
    }

    auto before = [&](size_t m, size_t n) {
        return nodes_[m].time < nodes_[n].time - kSameTime ||
               (nodes_[m].step == nodes_[n].step && nodes_[m].kind == PlanNode::Kind::start &&
                nodes_[n].kind == PlanNode::Kind::end);
    };
    // Causal: the latest earlier node that achieved each need.
    for (size_t k = 0; k < order.size(); ++k) {
        const size_t n = order[k];
        auto support = [&](const std::set<pddl::Atom>& needs, auto achieved) {
            for (const pddl::Atom& p : needs)
                for (size_t j = k; j-- > 0;) {
                    const size_t m = order[j];
                    if (before(m, n) && achieved(replayed[m].at).count(p)) {
                        add_edge({m, n, PlanEdge::Kind::causal, 0, std::numeric_limits<double>::infinity(),
                                  pddl::to_pddl(p)});
                        break;
                    }
                }
        };
        for (const Footprint* f : {&replayed[n].at, &replayed[n].over_all}) {
            support(f->need_true, [](const Footprint& x) -> const std::set<pddl::Atom>& { return x.adds; });
            support(f->need_false,
                    [](const Footprint& x) -> const std::set<pddl::Atom>& { return x.deletes; });
            support(f->reads, [](const Footprint& x) -> const std::set<pddl::Atom>& { return x.writes; });
        }
    }
    // Interference: a later node must not undo what an earlier one needed or did.
    for (size_t k = 0; k < order.size(); ++k)
        for (size_t j = 0; j < k; ++j) {
            const size_t m = order[j], n = order[k];
            if (!before(m, n) || nodes_[m].step == nodes_[n].step) continue;
            const Footprint& fm = replayed[m].at;
            const Footprint& fn = replayed[n].at;
            const pddl::Atom* clash = first_common(fn.deletes, fm.need_true);
            if (!clash) clash = first_common(fn.deletes, fm.adds);
            if (!clash) clash = first_common(fn.adds, fm.need_false);
            if (!clash) clash = first_common(fn.adds, fm.deletes);
            if (!clash) clash = first_common(fn.writes, fm.reads);
            if (!clash) clash = first_common(fn.writes, fm.writes);
            if (clash)
                add_edge({m, n, PlanEdge::Kind::interference, 0, std::numeric_limits<double>::infinity(),
                          pddl::to_pddl(*clash)});
            // An invariant holds until its action ends: a later destroyer waits
            // for that end, even one the plan puts at the very same time.
            if (nodes_[m].kind == PlanNode::Kind::start) {
                const size_t end = end_node(nodes_[m].step);
                const Footprint& inv = replayed[m].over_all;
                const pddl::Atom* broken = first_common(fn.deletes, inv.need_true);
                if (!broken) broken = first_common(fn.adds, inv.need_false);
                if (!broken) broken = first_common(fn.writes, inv.reads);
                if (broken && nodes_[end].time <= nodes_[n].time + kSameTime)
                    add_edge({end, n, PlanEdge::Kind::interference, 0,
                              std::numeric_limits<double>::infinity(), pddl::to_pddl(*broken)});
            }
        }
}

void PlanGraph::add_edge(PlanEdge edge) {
    for (const PlanEdge& e : edges_)
        if (e.from == edge.from && e.to == edge.to) return;  // one ordering is enough
    edges_.push_back(std::move(edge));
}

std::vector<std::size_t> PlanGraph::predecessors(std::size_t node) const {
    std::vector<std::size_t> out;
    for (const PlanEdge& e : edges_)
        if (e.to == node) out.push_back(e.from);
    return out;
}

std::optional<std::size_t> PlanGraph::achiever(const pddl::Atom& fact) const {
    const auto adder = last_adder_.find(fact);
    if (adder == last_adder_.end()) return std::nullopt;
    return nodes_[adder->second].step;
}

nlohmann::json PlanGraph::to_json() const {
    nlohmann::json nodes = nlohmann::json::array(), edges = nlohmann::json::array();
    for (const PlanNode& n : nodes_)
        nodes.push_back({{"id", n.id},
                         {"kind", n.kind == PlanNode::Kind::start ? "start" : "end"},
                         {"step", n.step},
                         {"time", n.time},
                         {"action", n.action}});
    for (const PlanEdge& e : edges_) {
        nlohmann::json j = {{"from", e.from}, {"to", e.to}, {"kind", to_string(e.kind)}, {"lower", e.lower}};
        j["upper"] = std::isinf(e.upper) ? nlohmann::json() : nlohmann::json(e.upper);
        if (!e.reason.empty()) j["reason"] = e.reason;
        edges.push_back(j);
    }
    return {{"nodes", nodes}, {"edges", edges}};
}

std::string PlanGraph::to_dot() const {
    std::ostringstream out;
    out << "digraph plan {\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n";
    for (const PlanNode& n : nodes_)
        out << "  n" << n.id << " [label=\"" << (n.kind == PlanNode::Kind::start ? "start " : "end ")
            << n.action << "\\n"
            << number(n.time) << "\"];\n";
    for (const PlanEdge& e : edges_) {
        out << "  n" << e.from << " -> n" << e.to << " [label=\"[" << number(e.lower) << ", "
            << number(e.upper) << "]";
        if (!e.reason.empty()) out << "\\n" << e.reason;
        out << "\"";
        if (e.kind == PlanEdge::Kind::duration) out << ", style=bold";
        if (e.kind == PlanEdge::Kind::interference) out << ", style=dashed, color=red";
        out << "];\n";
    }
    out << "}\n";
    return out.str();
}

}  // namespace plansim::mission
