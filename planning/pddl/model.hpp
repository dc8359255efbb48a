// A planning model as it arrives from outside: a domain, a problem of it and
// the goals a caller brings in place of the problem's own (a mission's). The
// command line, the web API and the mission server all load one this way, so
// a fault reads the same everywhere: which text it is in (the domain, the
// problem, goals[i]) and, as typed fields, where in that text.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "planning/pddl/ast.hpp"
#include "planning/pddl/error.hpp"

namespace plansim::pddl {

struct Model {
    Domain domain;
    Problem problem;
    std::vector<Condition> goals;  // the goals given to load_model, parsed, in their order
};

// The texts a model is loaded from.
enum class ModelPart { Domain, Problem, Goal };

// A PddlError of one of a model's texts: what(), where() and message() are
// the parser's; part() and goal() say which text it is in.
class ModelError : public PddlError {
public:
    ModelError(ModelPart part, const PddlError& error, std::size_t goal = 0)
        : PddlError(error), part_(part), goal_(goal) {}

    ModelPart part() const { return part_; }
    std::size_t goal() const { return goal_; }  // which goal, when part() is Goal
    // "domain", "problem" or "goals[I]": the name mission specs and the web
    // API give the part.
    std::string part_name() const;

private:
    ModelPart part_;
    std::size_t goal_;
};

// Parses the domain, then the problem against it, then each goal against
// both. `domain_file` and `problem_file` name the texts in locations; goal I
// is named "goals[I]". Throws ModelError at the first fault.
Model load_model(std::string_view domain_text, const std::string& domain_file, std::string_view problem_text,
                 const std::string& problem_file, const std::vector<std::string>& goals = {});

// As load_model without goals, reading each file just before parsing it; a
// file that cannot be read is a ModelError at line 0, column 0 of that file.
Model load_model_files(const std::string& domain_path, const std::string& problem_path);

// The goals alone, against a domain and problem loaded before (a world's,
// parsed once for many missions); goal I fails as load_model's would.
std::vector<Condition> parse_goals(const std::vector<std::string>& goals, const Domain& domain,
                                   const Problem& problem);

}  // namespace plansim::pddl
