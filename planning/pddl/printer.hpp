// The model back to PDDL text. Whole domains and problems come out indented
// for people to read; parsing that text gives back an equal model (the round
// trip the tests check), and the reference tools accept it.
#pragma once

#include <string>

#include "planning/pddl/ast.hpp"

namespace plansim::pddl {

std::string to_pddl(const Domain& domain);
std::string to_pddl(const Problem& problem);

// One-line forms, for messages, logs and the knowledge-base services.
std::string to_pddl(const Atom& atom);
std::string to_pddl(const Condition& condition);
std::string to_pddl(const Effect& effect);
std::string to_pddl(const NumericExpr& expression);
std::string to_pddl(const DurationConstraint& constraint);
std::string to_pddl(const TimedLiteral& literal);

// "?a ?b - waypoint ?r - robot": names grouped by type.
std::string to_pddl(const std::vector<TypedName>& typed_list);

// The shortest decimal text that reads back as the same double ("10", "0.1",
// "2.5"), never in exponent form, which not every PDDL reader takes.
std::string format_number(double value);

}  // namespace plansim::pddl
