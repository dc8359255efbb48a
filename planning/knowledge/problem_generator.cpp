#include "planning/knowledge/problem_generator.hpp"

#include <algorithm>

#include "planning/knowledge/model_update.hpp"
#include "planning/pddl/printer.hpp"
#include "planning/state/state.hpp"

namespace plansim::knowledge {

using pddl::Condition;
using pddl::TimedLiteral;

namespace {

// Objects grouped by type, in the domain's order of types, so the printer can
// write one "a b c - waypoint" line per type.
void sort_by_type(const pddl::Domain& domain, std::vector<pddl::TypedName>& objects) {
    auto rank = [&](const pddl::TypedName& o) {
        const auto& t = o.types.front();
        auto it = std::find_if(domain.types.begin(), domain.types.end(),
                               [&](const pddl::TypeDecl& d) { return d.name == t; });
        return it == domain.types.end() ? -1 : static_cast<int>(it - domain.types.begin());
    };
    std::stable_sort(objects.begin(), objects.end(),
                     [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
}

// Applies the timed literals at or before `now` to `s`, time after time, each
// time's deletions before its additions (PDDL 2.1, as for any happening), and
// returns the later ones re-timed relative to `now`.
std::vector<TimedLiteral> advance(std::vector<TimedLiteral> timed, double now, state::State& s) {
    std::stable_sort(timed.begin(), timed.end(),
                     [](const TimedLiteral& a, const TimedLiteral& b) { return a.time < b.time; });
    std::vector<TimedLiteral> future;
    for (size_t i = 0; i < timed.size();) {
        const double t = timed[i].time;
        size_t end = i;
        while (end < timed.size() && timed[end].time == t) ++end;
        if (t > now) {
            for (; i < end; ++i) future.push_back({timed[i].time - now, timed[i].atom, timed[i].positive});
            continue;
        }
        state::Changes happening;
        for (; i < end; ++i)
            (timed[i].positive ? happening.adds : happening.deletes).push_back(timed[i].atom);
        state::apply(happening, s);
    }
    return future;
}

// Requirements the problem needs that the domain does not declare: our parser
// takes them from either, and VAL warns about timed literals without one.
void add_requirements(const pddl::Domain& domain, pddl::Problem& p) {
    auto has = [&](const pddl::Name& r) {
        return domain.has_requirement(r) ||
               std::find(p.requirements.begin(), p.requirements.end(), r) != p.requirements.end();
    };
    if (!p.timed_literals.empty() && !has("timed-initial-literals"))
        p.requirements.push_back("timed-initial-literals");
}

}  // namespace

pddl::Problem generate_problem(const pddl::Domain& domain, const pddl::Problem& snapshot,
                               const GeneratorOptions& options) {
    pddl::Problem p;
    p.name = options.problem_name.empty() ? snapshot.name : options.problem_name;
    p.domain_name = domain.name;
    p.requirements = snapshot.requirements;
    p.objects = snapshot.objects;
    sort_by_type(domain, p.objects);

    state::State s = state::initial_state(snapshot);
    p.timed_literals =
        options.now ? advance(snapshot.timed_literals, *options.now, s) : snapshot.timed_literals;
    p.init.assign(s.facts.begin(), s.facts.end());
    for (const auto& [head, value] : s.fluents) p.init_fluents.push_back({head, value});

    const auto universe = state::universe(domain, snapshot);
    const state::Evaluator eval(domain, universe);
    p.goal.kind = Condition::Kind::And;  // all achieved: the empty (and)
    for (const auto& g : detail::conjuncts(snapshot.goal))
        if (!options.open_goals_only || !eval.holds(g, s, {})) p.goal.children.push_back(g);

    p.metric = snapshot.metric;
    add_requirements(domain, p);
    return p;
}

pddl::Problem ProblemGenerator::generate(const GeneratorOptions& options) const {
    return generate_problem(kb_.domain(), kb_.problem(), options);
}

std::string ProblemGenerator::generate_text(const GeneratorOptions& options) const {
    return pddl::to_pddl(generate(options));
}

}  // namespace plansim::knowledge
