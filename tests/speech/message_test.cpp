#include "sim/speech/message.hpp"

#include <gtest/gtest.h>

#include "sim/speech/message_check.hpp"
#include "sim/speech/spoken_number.hpp"

namespace speech = plansim::speech;

namespace {

speech::MessageTemplate exam() {
    return speech::MessageTemplate(speech::MessageTemplate::exam_reminder,
                                   {"one", "two", "three", "four", "five"});
}

speech::Transcript heard(const std::string& text) {
    speech::Transcript t;
    t.text = text;
    return t;
}

}  // namespace

TEST(SpokenNumber, RoundTripsEveryNumber) {
    EXPECT_EQ(speech::spoken_number(7), "seven");
    EXPECT_EQ(speech::spoken_number(40), "forty");
    EXPECT_EQ(speech::spoken_number(25), "twenty five");
    for (int n = 1; n <= speech::max_spoken_number; ++n)
        EXPECT_EQ(speech::parse_spoken_number(speech::spoken_number(n)), n);
    EXPECT_FALSE(speech::parse_spoken_number("twenty twenty"));
    EXPECT_THROW(speech::spoken_number(0), std::out_of_range);
    EXPECT_THROW(speech::spoken_number(100), std::out_of_range);
}

TEST(MessageTemplate, ExpandsAndParsesBack) {
    const auto t = exam();
    const speech::Message m{"three", 25};
    EXPECT_EQ(t.text(m), "Attention students of room three: twenty five minutes remain in your exam.");
    EXPECT_EQ(t.parse("attention students of room three twenty five minutes remain in your exam"), m);
    EXPECT_EQ(t.parse(t.text(m)), m);
    EXPECT_FALSE(t.parse("attention students of room six twenty minutes remain in your exam"));
    EXPECT_FALSE(t.parse("attention students of room three minutes remain in your exam"));
    EXPECT_FALSE(t.parse("attention students of room three twenty minutes remain in your exam now"));
    EXPECT_FALSE(t.parse(""));
}

TEST(MessageTemplate, PrefersTheLongestRoomName) {
    const speech::MessageTemplate t("Room {room}, {minutes} minutes left", {"ten", "ten b"});
    EXPECT_EQ(t.parse("room ten b five minutes left"), (speech::Message{"ten b", 5}));
    EXPECT_EQ(t.parse("room ten five minutes left"), (speech::Message{"ten", 5}));
}

TEST(MessageTemplate, GrammarCanHearEveryRoomAndNumber) {
    const std::string g = exam().jsgf();
    EXPECT_NE(
        g.find("public <message> = attention students of room <room> <minutes> minutes remain in your exam;"),
        std::string::npos)
        << g;
    EXPECT_NE(g.find("<room> = one | two | three | four | five;"), std::string::npos) << g;
    EXPECT_NE(g.find("| twenty five |"), std::string::npos) << g;
    EXPECT_NE(g.find("| ninety nine;"), std::string::npos) << g;
    const auto words = exam().vocabulary();
    for (const char* w : {"attention", "exam", "ninety", "thirteen", "five"})
        EXPECT_NE(std::find(words.begin(), words.end(), w), words.end()) << w;
}

TEST(MessageTemplate, RejectsBadTemplatesAndMessages) {
    EXPECT_THROW(speech::MessageTemplate("room {room}", {"one"}), std::invalid_argument);     // no minutes
    EXPECT_THROW(speech::MessageTemplate("{minutes} in {room}", {}), std::invalid_argument);  // no rooms
    EXPECT_THROW(speech::MessageTemplate("{minutes} {hours}", {}), std::invalid_argument);    // unknown slot
    EXPECT_THROW(speech::MessageTemplate("{minutes", {}), std::invalid_argument);             // not closed
    EXPECT_THROW(exam().text({"six", 5}), std::invalid_argument);
    EXPECT_THROW(exam().text({"one", 0}), std::invalid_argument);
    EXPECT_NO_THROW(speech::MessageTemplate("{minutes} minutes remain", {}).text({"", 5}));
}

TEST(WordErrorRate, CountsEditsOverTheReference) {
    using V = std::vector<std::string>;
    EXPECT_DOUBLE_EQ(speech::word_error_rate(V{"a", "b", "c", "d"}, V{"a", "b", "c", "d"}), 0.0);
    EXPECT_DOUBLE_EQ(speech::word_error_rate(V{"a", "b", "c", "d"}, V{"a", "x", "c"}), 0.5);
    EXPECT_DOUBLE_EQ(speech::word_error_rate(V{"a", "b"}, V{}), 1.0);
    EXPECT_DOUBLE_EQ(speech::word_error_rate(V{"a"}, V{"b", "c", "d"}), 3.0);
}

TEST(MessageCheck, MatchesOnlyTheSaidContent) {
    const auto t = exam();
    const speech::MessageCheck check;
    const speech::Message said{"two", 20};
    const auto ok =
        check.check(t, said, heard("attention students of room two twenty minutes remain in your exam"));
    EXPECT_TRUE(ok.matched) << ok.reason;
    EXPECT_DOUBLE_EQ(ok.word_error_rate, 0.0);

    const auto wrong_room =
        check.check(t, said, heard("attention students of room three twenty minutes remain in your exam"));
    EXPECT_FALSE(wrong_room.matched);
    EXPECT_EQ(wrong_room.reason, "heard room three, said room two");

    // One word in eleven: within the word error rate threshold, but the minutes differ.
    const auto wrong_minutes =
        check.check(t, said, heard("attention students of room two twelve minutes remain in your exam"));
    EXPECT_FALSE(wrong_minutes.matched);
    EXPECT_EQ(wrong_minutes.reason, "heard 12 minutes, said 20");

    const auto nothing = check.check(t, said, heard(""));
    EXPECT_FALSE(nothing.matched);
    EXPECT_EQ(nothing.reason, "nothing was recognised");
}

TEST(MessageCheck, ThresholdAppliesToTheWholeSentence) {
    // A looser template whose sentence may differ from the said one in its words.
    const speech::MessageTemplate t("{minutes} minutes", {});
    const speech::MessageCheck strict{0.0};
    const auto r = strict.check(t, {"", 5}, heard("five minutes"));
    EXPECT_TRUE(r.matched) << r.reason;
}
