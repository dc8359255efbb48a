// The first stage of reading PDDL: text to a tree of symbols and lists, each
// node knowing its line and column. Grammar-level reading (parser.hpp) walks
// this tree, so every later error can point at the exact place.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "planning/pddl/ast.hpp"

namespace plansim::pddl {

struct SExpr {
    bool is_list = false;
    std::string atom;  // for a symbol: its text, lower-cased
    std::vector<SExpr> items;
    SourceLocation where;
    SourceLocation end;  // for a list: its closing parenthesis

    bool is_symbol() const { return !is_list; }
    bool is_symbol(std::string_view s) const { return !is_list && atom == s; }
};

// Nesting beyond this depth is rejected (not recursed into), so hostile input
// cannot exhaust the stack. Real domains stay below 30.
inline constexpr int kMaxNesting = 512;

// Reads every top-level expression of `text`. Comments run from ';' to the end
// of the line. Throws PddlError on unbalanced parentheses, stray bytes or
// nesting beyond kMaxNesting.
std::vector<SExpr> read_sexprs(std::string_view text, const std::string& file);

}  // namespace plansim::pddl
