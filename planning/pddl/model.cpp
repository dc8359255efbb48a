#include "planning/pddl/model.hpp"

#include "planning/pddl/parser.hpp"

namespace plansim::pddl {
namespace {

std::string goal_name(std::size_t i) { return "goals[" + std::to_string(i) + "]"; }

// Runs `parse`; a PddlError it throws comes out as the error of `part`.
template <class Parse>
auto in_part(ModelPart part, Parse&& parse, std::size_t goal = 0) {
    try {
        return parse();
    } catch (const PddlError& e) {
        throw ModelError(part, e, goal);
    }
}

}  // namespace

std::string ModelError::part_name() const {
    switch (part_) {
        case ModelPart::Domain: return "domain";
        case ModelPart::Problem: return "problem";
        case ModelPart::Goal: return goal_name(goal_);
    }
    return "model";
}

Model load_model(std::string_view domain_text, const std::string& domain_file, std::string_view problem_text,
                 const std::string& problem_file, const std::vector<std::string>& goals) {
    Model m;
    m.domain = in_part(ModelPart::Domain, [&] { return parse_domain(domain_text, domain_file); });
    m.problem =
        in_part(ModelPart::Problem, [&] { return parse_problem(problem_text, problem_file, m.domain); });
    m.goals = parse_goals(goals, m.domain, m.problem);
    return m;
}

Model load_model_files(const std::string& domain_path, const std::string& problem_path) {
    Model m;
    m.domain = in_part(ModelPart::Domain, [&] { return read_domain_file(domain_path); });
    m.problem = in_part(ModelPart::Problem, [&] { return read_problem_file(problem_path, m.domain); });
    return m;
}

std::vector<Condition> parse_goals(const std::vector<std::string>& goals, const Domain& domain,
                                   const Problem& problem) {
    std::vector<Condition> out;
    for (std::size_t i = 0; i < goals.size(); ++i)
        out.push_back(in_part(
            ModelPart::Goal, [&] { return parse_goal(goals[i], goal_name(i), domain, problem); }, i));
    return out;
}

}  // namespace plansim::pddl
