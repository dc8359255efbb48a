// The one error type of the PDDL front end: a message pinned to a place in a file.
#pragma once

#include <stdexcept>
#include <string>

#include "planning/pddl/ast.hpp"

namespace plansim::pddl {

class PddlError : public std::runtime_error {
public:
    PddlError(SourceLocation where, std::string message)
        : std::runtime_error(format(where, message)),
          where_(std::move(where)),
          message_(std::move(message)) {}

    const SourceLocation& where() const { return where_; }
    // The message without the "FILE:LINE:COL: " prefix that what() carries.
    const std::string& message() const { return message_; }

private:
    static std::string format(const SourceLocation& w, const std::string& m) {
        return (w.file.empty() ? std::string("<input>") : w.file) + ":" + std::to_string(w.line) + ":" +
               std::to_string(w.column) + ": " + m;
    }
    SourceLocation where_;
    std::string message_;
};

}  // namespace plansim::pddl
