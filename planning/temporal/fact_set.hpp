// A set of facts of a ground task, one bit each: the world part of a search
// state, compared and hashed word by word.
#pragma once

#include <cstdint>
#include <vector>

#include "planning/grounding/task.hpp"

namespace plansim::temporal {

using grounding::FactId;

class FactSet {
public:
    FactSet() = default;
    explicit FactSet(size_t n) : words_((n + 63) / 64, 0) {}
    bool test(FactId f) const { return (words_[f >> 6] >> (f & 63)) & 1u; }
    void set(FactId f) { words_[f >> 6] |= uint64_t{1} << (f & 63); }
    void reset(FactId f) { words_[f >> 6] &= ~(uint64_t{1} << (f & 63)); }
    const std::vector<uint64_t>& words() const { return words_; }
    bool operator==(const FactSet&) const = default;

private:
    std::vector<uint64_t> words_;
};

}  // namespace plansim::temporal
