#include "planning/grounding/constraint_compilation.hpp"

#include <string>
#include <vector>

#include "planning/grounding/grounder.hpp"

namespace plansim::grounding {
namespace {

using pddl::Condition;
using K = Condition::Kind;

Condition conjunction(std::vector<Condition> parts) {
    Condition c;
    c.children = std::move(parts);
    return c;
}

Condition timed(pddl::TimeSpec t, const Condition& body) {
    Condition c;
    c.kind = K::Timed;
    c.time = t;
    c.children.push_back(body);
    return c;
}

class Compiler {
public:
    Compiler(const pddl::Domain& d, const pddl::Problem& p) { out_ = {d, p, {}}; }

    CompiledConstraints run() {
        collect(out_.domain.constraints, "the domain's :constraints");
        collect(out_.problem.constraints, "the problem's :constraints");
        out_.domain.constraints = {};
        out_.problem.constraints = {};
        if (!invariants_.empty()) add_invariant(conjunction(invariants_));
        return std::move(out_);
    }

private:
    void collect(const Condition& c, const std::string& where) {
        // The parser puts an operator at each leaf of :constraints, so a part
        // with none is what is left of dropped preferences: true.
        if (pddl::first_pddl3_construct(c).empty()) return;
        switch (c.kind) {
            case K::And:
                for (const Condition& x : c.children) collect(x, where);
                return;
            case K::Always: invariants_.push_back(c.children.at(0)); return;
            case K::Sometime: add_monitor(c.children.at(0)); return;
            case K::Forall:
                if (c.children.at(0).kind ==
                    K::Always) {  // (forall (?x) (always φ)) = (always (forall (?x) φ))
                    Condition all = c;
                    all.children.at(0) = c.children.at(0).children.at(0);
                    invariants_.push_back(std::move(all));
                    return;
                }
                break;
            default: break;
        }
        const std::string what =
            pddl::first_pddl3_construct(c) + (c.kind == K::Forall ? " under forall" : "");
        throw UnsupportedFeature("PDDL 3 " + what + " in " + where +
                                 ": this planner compiles hard always, sometime and forall over always only");
    }

    void add_invariant(const Condition& phi) {
        for (auto& a : out_.domain.actions) a.precondition = conjunction({a.precondition, phi});
        for (auto& a : out_.domain.durative_actions)
            a.condition =
                conjunction({a.condition, timed(pddl::TimeSpec::AtStart, phi),
                             timed(pddl::TimeSpec::OverAll, phi), timed(pddl::TimeSpec::AtEnd, phi)});
        out_.problem.goal = conjunction({out_.problem.goal, phi});
    }

    void add_monitor(const Condition& phi) {
        const pddl::Name name = "plansim-sometime-" + std::to_string(++monitors_);
        out_.domain.predicates.push_back({name, {}});
        pddl::Action reach;
        reach.name = name;
        reach.precondition = phi;
        reach.effect.kind = pddl::Effect::Kind::Add;
        reach.effect.atom = {name, {}};
        out_.domain.actions.push_back(std::move(reach));
        out_.internal_actions.insert(name);
        Condition reached;
        reached.kind = K::Atom;
        reached.atom = {name, {}};
        out_.problem.goal = conjunction({out_.problem.goal, reached});
    }

    CompiledConstraints out_;
    std::vector<Condition> invariants_;
    int monitors_ = 0;
};

}  // namespace

CompiledConstraints compile_constraints(const pddl::Domain& domain, const pddl::Problem& problem) {
    return Compiler(domain, problem).run();
}

}  // namespace plansim::grounding
