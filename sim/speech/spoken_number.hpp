#pragma once
// Whole numbers as English words, the way the robot says them and the
// recogniser writes them: 25 <-> "twenty five".
#include <optional>
#include <string>

namespace plansim::speech {

inline constexpr int max_spoken_number = 99;

// Throws std::out_of_range outside 1..max_spoken_number.
std::string spoken_number(int n);

// The number the words name, if they name one in 1..max_spoken_number.
std::optional<int> parse_spoken_number(const std::string& words);

// The -teen number said with the same start as the -ty number n: 15 for 50;
// none for the others (20 has no twin).
std::optional<int> teen_twin(int n);

}  // namespace plansim::speech
