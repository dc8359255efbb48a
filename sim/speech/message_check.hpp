#pragma once
// Did the room hear what the robot said? The transcript is compared with the
// expected message: the content that matters (room, minutes) must be heard
// exactly, and the words as a whole within a word-error-rate threshold.
#include <optional>
#include <string>
#include <vector>

#include "sim/speech/message.hpp"
#include "sim/speech/recognizer.hpp"

namespace plansim::speech {

// Levenshtein distance over words divided by the reference's length.
double word_error_rate(const std::vector<std::string>& reference, const std::vector<std::string>& heard);

struct CheckResult {
    bool matched = false;
    double word_error_rate = 1.0;
    std::optional<Message> heard;  // the slots read from the transcript, if it has the template's shape
    std::string reason;            // why it matched or not, for the event log
};

struct MessageCheck {
    double max_word_error_rate = 0.2;

    CheckResult check(const MessageTemplate& message_template, const Message& said,
                      const Transcript& transcript) const;
};

}  // namespace plansim::speech
