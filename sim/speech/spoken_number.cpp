#include "sim/speech/spoken_number.hpp"

#include <array>
#include <stdexcept>

namespace plansim::speech {
namespace {

constexpr std::array<const char*, 20> below_twenty = {
    "zero",     "one",     "two",     "three",     "four",     "five",    "six",
    "seven",    "eight",   "nine",    "ten",       "eleven",   "twelve",  "thirteen",
    "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"};
constexpr std::array<const char*, 10> tens = {"",      "",      "twenty",  "thirty", "forty",
                                              "fifty", "sixty", "seventy", "eighty", "ninety"};

}  // namespace

std::string spoken_number(int n) {
    if (n < 1 || n > max_spoken_number)
        throw std::out_of_range("spoken_number: " + std::to_string(n) + " is outside 1.." +
                                std::to_string(max_spoken_number));
    if (n < 20) return below_twenty[n];
    std::string words = tens[n / 10];
    if (n % 10 != 0) words += std::string(" ") + below_twenty[n % 10];
    return words;
}

std::optional<int> parse_spoken_number(const std::string& words) {
    for (int n = 1; n <= max_spoken_number; ++n)
        if (spoken_number(n) == words) return n;
    return std::nullopt;
}

std::optional<int> teen_twin(int n) {
    if (n < 30 || n > 90 || n % 10 != 0) return std::nullopt;
    return n / 10 + 10;
}

}  // namespace plansim::speech
