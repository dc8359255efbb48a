#include "planning/plan/plan.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "planning/pddl/error.hpp"
#include "planning/pddl/parser.hpp"

namespace plansim::plan {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Printable ASCII but for the delimiters of a step.
bool is_name_char(char c) {
    return c > 0x20 && c < 0x7f && c != '(' && c != ')' && c != '[' && c != ']' && c != ';';
}

bool starts_number(char c) {
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-';
}

bool is_number_char(char c) {
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-' || c == 'e' ||
           c == 'E';
}

// Bytes as they may appear in a message: control and non-ASCII bytes as \xNN.
std::string printable(std::string_view s) {
    std::string out;
    for (unsigned char c : s) {
        if (c >= 0x20 && c < 0x7f) {
            out += static_cast<char>(c);
        } else {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            out += buf;
        }
    }
    return out;
}

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// A comment that opens a new solution in planner output.
bool announces_solution(std::string_view comment) {
    const std::string c = lower(comment);
    return c.find("plan found") != std::string::npos || c.find("solution found") != std::string::npos;
}

// Reads one step from a line (its comment already cut off).
class LineReader {
public:
    LineReader(std::string_view text, const std::string& file, int line)
        : text_(text), file_(file), line_(line) {}

    // True when the line begins like a step: a number, a colon, a parenthesis.
    bool looks_like_step() const {
        std::size_t p = skip(0);
        if (p >= text_.size() || !starts_number(text_[p])) return false;
        while (p < text_.size() && is_number_char(text_[p])) ++p;
        p = skip(p);
        if (p >= text_.size() || text_[p] != ':') return false;
        p = skip(p + 1);
        return p < text_.size() && text_[p] == '(';
    }

    PlanStep read_step() {
        PlanStep step;
        pos_ = skip(0);
        step.where = here();
        step.time = read_number("a start time");
        pos_ = skip(pos_);
        expect(':', "':' after the start time");
        pos_ = skip(pos_);
        expect('(', "'(' opening the action");
        pos_ = skip(pos_);
        step.action.name = read_name("the action's name");
        for (;;) {
            pos_ = skip(pos_);
            if (pos_ < text_.size() && text_[pos_] == ')') break;
            if (pos_ >= text_.size()) fail("')' closing the action");
            step.action.args.push_back(pddl::Term{read_name("an object name or ')'")});
        }
        ++pos_;  // ')'
        pos_ = skip(pos_);
        if (pos_ < text_.size() && text_[pos_] == '[') {
            ++pos_;
            pos_ = skip(pos_);
            step.duration = read_number("a duration");
            pos_ = skip(pos_);
            expect(']', "']' closing the duration");
            pos_ = skip(pos_);
        }
        if (pos_ < text_.size())
            fail(step.duration ? "the end of the line after the duration"
                               : "'[' opening the duration, or the end of the line");
        return step;
    }

private:
    std::size_t skip(std::size_t p) const {
        while (p < text_.size() && is_space(text_[p])) ++p;
        return p;
    }

    pddl::SourceLocation here() const { return {file_, line_, static_cast<int>(pos_) + 1}; }

    [[noreturn]] void fail(const std::string& expected) const {
        std::string found = "the end of the line";
        if (pos_ < text_.size()) {
            std::size_t end = pos_ + 1;
            if (is_name_char(text_[pos_]))
                while (end < text_.size() && is_name_char(text_[end]) && end - pos_ < 24) ++end;
            found = "'" + printable(text_.substr(pos_, end - pos_)) + "'";
        }
        throw pddl::PddlError(here(), "expected " + expected + ", found " + found);
    }

    void expect(char c, const std::string& what) {
        if (pos_ >= text_.size() || text_[pos_] != c) fail(what);
        ++pos_;
    }

    double read_number(const std::string& what) {
        std::size_t end = pos_;
        while (end < text_.size() && is_number_char(text_[end])) ++end;
        double value = 0.0;
        if (!pddl::parse_number(text_.substr(pos_, end - pos_), value)) fail(what + " (a number)");
        pos_ = end;
        return value;
    }

    std::string read_name(const std::string& what) {
        std::size_t end = pos_;
        while (end < text_.size() && is_name_char(text_[end])) ++end;
        if (end == pos_) fail(what);
        if (text_[pos_] == '?') fail(what + " (a plan names objects, not variables)");
        std::string name = lower(text_.substr(pos_, end - pos_));
        pos_ = end;
        return name;
    }

    std::string_view text_;
    const std::string& file_;
    int line_;
    std::size_t pos_ = 0;
};

std::string format_number(double v) {
    if (v == 0.0) v = 0.0;  // no "-0.000"
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    // A value that rounds to zero from below still prints "-0.000".
    if (std::string_view(buf) == "-0.000") return "0.000";
    return buf;
}

}  // namespace

Plan parse_plan(std::string_view text, const std::string& file, const ParseOptions& options) {
    Plan block;
    bool announced = false;  // a solution comment since the last step
    bool gap = false;        // a line that is not a step since the last step
    int line_no = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t nl = text.find('\n', start);
        if (nl == std::string_view::npos) nl = text.size();
        std::string_view line = text.substr(start, nl - start);
        ++line_no;
        start = nl + 1;

        std::string_view content = line;
        std::string_view comment;
        if (auto semi = line.find(';'); semi != std::string_view::npos) {
            content = line.substr(0, semi);
            comment = line.substr(semi);
        }
        if (announces_solution(comment)) announced = true;

        LineReader reader(content, file, line_no);
        const bool blank = std::all_of(content.begin(), content.end(), is_space);
        // A plan file has nothing but steps, comments and blank lines, so any
        // other line is read as a step to say exactly what is wrong with it.
        if (blank || (options.planner_output && !reader.looks_like_step())) {
            gap = true;
            continue;
        }
        PlanStep step = reader.read_step();
        if (!block.steps.empty()) {
            const bool new_block =
                announced || (gap && (options.planner_output || step.time < block.steps.back().time));
            if (new_block) block.steps.clear();
        }
        block.steps.push_back(std::move(step));
        announced = gap = false;
    }
    return block;
}

Plan read_plan_file(const std::string& path, const ParseOptions& options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw pddl::PddlError({path, 0, 0}, "cannot open the plan file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw pddl::PddlError({path, 0, 0}, "cannot read the plan file");
    return parse_plan(text.str(), path, options);
}

std::string to_text(const pddl::Atom& action) {
    std::string out = "(" + action.name;
    for (const auto& arg : action.args) out += " " + arg.name;
    out += ")";
    return out;
}

std::string to_text(const Plan& plan) {
    std::string out;
    for (const auto& step : plan.steps) {
        out += format_number(step.time) + ": " + to_text(step.action);
        if (step.duration) out += "  [" + format_number(*step.duration) + "]";
        out += "\n";
    }
    return out;
}

double end_time(const Plan& plan) {
    double end = 0.0;
    for (const auto& step : plan.steps) end = std::max(end, step.time + step.duration.value_or(0.0));
    return end;
}

}  // namespace plansim::plan
