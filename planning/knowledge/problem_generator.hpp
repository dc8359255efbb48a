// The problem generator: a PDDL problem from the knowledge base, as ROSPlan's
// problem interface writes one before each (re-)plan: the objects by type, the
// current facts and fluents, the timed initial literals still to come, the
// goals not yet achieved and the metric. The text is plain PDDL 2.1 that our
// parser and the reference tools (POPF, VAL) read.
#pragma once

#include <optional>
#include <string>

#include "planning/knowledge/knowledge_base.hpp"
#include "planning/pddl/ast.hpp"

namespace plansim::knowledge {

struct GeneratorOptions {
    // The mission's time. When set, timed literals at or before it have
    // happened and are applied to the init; later ones are re-timed relative
    // to it, since a planner's time 0 is now.
    std::optional<double> now;
    // Only the goals that do not hold yet (in the state after past timed
    // literals); false keeps all of them, which a round trip wants.
    bool open_goals_only = true;
    // The problem's name; the knowledge base's when empty.
    std::string problem_name;
};

// The problem for `snapshot` (a KnowledgeBase::problem()) of `domain`.
pddl::Problem generate_problem(const pddl::Domain& domain, const pddl::Problem& snapshot,
                               const GeneratorOptions& options = {});

class ProblemGenerator {
public:
    explicit ProblemGenerator(const KnowledgeBase& kb) : kb_(kb) {}

    // From one consistent snapshot of the knowledge base.
    pddl::Problem generate(const GeneratorOptions& options = {}) const;
    // The same, as PDDL text.
    std::string generate_text(const GeneratorOptions& options = {}) const;

private:
    const KnowledgeBase& kb_;
};

}  // namespace plansim::knowledge
