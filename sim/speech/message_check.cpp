#include "sim/speech/message_check.hpp"

#include <algorithm>
#include <cstdio>

namespace plansim::speech {
namespace {

std::string describe(const MessageTemplate& t, const Message& m) {
    return (t.has_room() ? "room " + m.room + ", " : std::string()) + std::to_string(m.minutes) + " minutes";
}

std::string percent(double rate) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * rate);
    return buf;
}

}  // namespace

double word_error_rate(const std::vector<std::string>& reference, const std::vector<std::string>& heard) {
    if (reference.empty()) return heard.empty() ? 0.0 : 1.0;
    std::vector<std::size_t> row(heard.size() + 1);
    for (std::size_t j = 0; j <= heard.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= reference.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= heard.size(); ++j) {
            const std::size_t substitute = diagonal + (reference[i - 1] == heard[j - 1] ? 0 : 1);
            diagonal = row[j];
            row[j] = std::min({substitute, row[j] + 1, row[j - 1] + 1});
        }
    }
    return static_cast<double>(row[heard.size()]) / reference.size();
}

CheckResult MessageCheck::check(const MessageTemplate& message_template, const Message& said,
                                const Transcript& transcript) const {
    CheckResult result;
    result.word_error_rate =
        word_error_rate(words_of(message_template.text(said)), words_of(transcript.text));
    result.heard = message_template.parse(transcript.text);
    const std::string wer = "word error rate " + percent(result.word_error_rate);
    if (transcript.text.empty()) {
        result.reason = "nothing was recognised";
    } else if (!result.heard) {
        result.reason = "heard \"" + transcript.text + "\", not a message of the expected form (" + wer + ")";
    } else if (message_template.has_room() && result.heard->room != said.room) {
        result.reason = "heard room " + result.heard->room + ", said room " + said.room;
    } else if (result.heard->minutes != said.minutes) {
        result.reason = "heard " + std::to_string(result.heard->minutes) + " minutes, said " +
                        std::to_string(said.minutes);
    } else if (result.word_error_rate > max_word_error_rate) {
        result.reason = wer + " above the threshold " + percent(max_word_error_rate);
    } else {
        result.matched = true;
        result.reason = "heard " + describe(message_template, said) + " (" + wer + ")";
    }
    return result;
}

}  // namespace plansim::speech
