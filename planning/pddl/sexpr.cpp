#include "planning/pddl/sexpr.hpp"

#include <cctype>

#include "planning/pddl/error.hpp"

namespace plansim::pddl {
namespace {

class Reader {
public:
    Reader(std::string_view text, const std::string& file) : text_(text), file_(file) {}

    std::vector<SExpr> read_all() {
        std::vector<SExpr> top;
        // An explicit stack instead of recursion: depth is bounded by kMaxNesting
        // and no input can overflow the call stack.
        std::vector<SExpr> open;
        for (skip_blank(); pos_ < text_.size(); skip_blank()) {
            const char c = text_[pos_];
            if (c == '(') {
                if (static_cast<int>(open.size()) >= kMaxNesting)
                    throw PddlError(here(), "nesting deeper than " + std::to_string(kMaxNesting) + " levels");
                SExpr list;
                list.is_list = true;
                list.where = here();
                advance();
                open.push_back(std::move(list));
            } else if (c == ')') {
                if (open.empty()) throw PddlError(here(), "unexpected ')' with no open '('");
                SExpr done = std::move(open.back());
                open.pop_back();
                done.end = here();
                advance();
                (open.empty() ? top : open.back().items).push_back(std::move(done));
            } else {
                SExpr sym = read_symbol();
                if (open.empty()) throw PddlError(sym.where, "expected '(' but found '" + sym.atom + "'");
                split_type_marker(sym, open.back().items);
            }
        }
        if (!open.empty())
            throw PddlError(open.back().where, "unbalanced parentheses: this '(' is never closed");
        return top;
    }

private:
    SourceLocation here() const { return {file_, line_, column_}; }

    // "?g -goods" is "?g - goods" to VAL, whose names start with a letter: a
    // '-' before a letter is the type marker, so the reader splits it off.
    static void split_type_marker(SExpr sym, std::vector<SExpr>& into) {
        if (sym.atom.size() < 2 || sym.atom[0] != '-' ||
            !std::isalpha(static_cast<unsigned char>(sym.atom[1]))) {
            into.push_back(std::move(sym));
            return;
        }
        SExpr marker;
        marker.where = sym.where;
        marker.atom = "-";
        into.push_back(std::move(marker));
        sym.atom.erase(0, 1);
        ++sym.where.column;
        into.push_back(std::move(sym));
    }

    void advance() {
        if (text_[pos_] == '\n') {
            ++line_;
            column_ = 1;
        } else {
            ++column_;
        }
        ++pos_;
    }

    void skip_blank() {
        while (pos_ < text_.size()) {
            const char c = text_[pos_];
            if (c == ';') {
                while (pos_ < text_.size() && text_[pos_] != '\n') advance();
            } else if (std::isspace(static_cast<unsigned char>(c))) {
                advance();
            } else {
                return;
            }
        }
    }

    static bool symbol_char(char c) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x21 || u > 0x7e) return false;  // controls, space, non-ASCII
        return c != '(' && c != ')' && c != ';';
    }

    SExpr read_symbol() {
        SExpr sym;
        sym.where = here();
        const size_t start = pos_;
        while (pos_ < text_.size() && symbol_char(text_[pos_])) advance();
        if (pos_ == start) {
            const auto byte = static_cast<unsigned char>(text_[pos_]);
            static const char* hex = "0123456789abcdef";
            std::string shown = "byte 0x";
            shown += hex[byte >> 4];
            shown += hex[byte & 15];
            throw PddlError(sym.where, "unexpected " + shown + " (PDDL is ASCII text)");
        }
        sym.atom.reserve(pos_ - start);
        for (size_t i = start; i < pos_; ++i)
            sym.atom += static_cast<char>(std::tolower(static_cast<unsigned char>(text_[i])));
        return sym;
    }

    std::string_view text_;
    const std::string& file_;
    size_t pos_ = 0;
    int line_ = 1;
    int column_ = 1;
};

}  // namespace

std::vector<SExpr> read_sexprs(std::string_view text, const std::string& file) {
    return Reader(text, file).read_all();
}

}  // namespace plansim::pddl
