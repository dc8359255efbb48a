// The IPC corpus of ../shared/pddl-corpus (274 domains, instances 1-2): every
// pair VAL's parser reads, plansim reads; the ones VAL refuses, plansim
// refuses with FILE:LINE:COL; and printing is a fixed point on all it reads.
// MANIFEST.tsv says which is which (VAL's verdict, recorded when the corpus
// was made).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "planning/pddl/error.hpp"
#include "planning/pddl/parser.hpp"
#include "planning/pddl/printer.hpp"

namespace plansim::pddl {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(PLANSIM_SHARED_DIR) / "pddl-corpus";

struct Entry {
    fs::path domain, problem;
    bool val_reads = false;
};

std::vector<Entry> manifest() {
    std::vector<Entry> out;
    std::ifstream in(kCorpus / "MANIFEST.tsv");
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
        std::vector<std::string> cols;
        std::istringstream fields(line);
        for (std::string c; std::getline(fields, c, '\t');) cols.push_back(c);
        if (cols.size() < 5) continue;
        out.push_back(
            {kCorpus / cols[0] / cols[2], kCorpus / cols[0] / (cols[1] + ".pddl"), cols[4] == "parsed"});
    }
    return out;
}

// Empty when print is a fixed point on the pair; else what differs.
std::string round_trip_failure(const Domain& d, const Problem& p) {
    const std::string domain_text = to_pddl(d);
    const Domain d2 = parse_domain(domain_text, d.file + " (printed)");
    if (!(d2 == d)) return d.file + ": the printed domain reads back as another model";
    if (to_pddl(d2) != domain_text) return d.file + ": printing the printed domain changes it";
    const std::string problem_text = to_pddl(p);
    const Problem p2 = parse_problem(problem_text, p.file + " (printed)", d2);
    if (!(p2 == p)) return p.file + ": the printed problem reads back as another model";
    if (to_pddl(p2) != problem_text) return p.file + ": printing the printed problem changes it";
    return "";
}

TEST(PddlCorpus, ReadsWhatValReadsRefusesWhatValRefusesAndRoundTrips) {
    if (!fs::exists(kCorpus / "MANIFEST.tsv"))
        GTEST_SKIP() << "no " << kCorpus << " (PLANSIM_SHARED_DIR has no pddl-corpus)";
    const std::vector<Entry> entries = manifest();
    size_t to_read = 0, read = 0, to_refuse = 0, refused = 0, round_trips = 0;
    for (const Entry& e : entries) {
        (e.val_reads ? to_read : to_refuse)++;
        try {
            const Domain d = read_domain_file(e.domain.string());
            const Problem p = read_problem_file(e.problem.string(), d);
            if (!e.val_reads) {
                ADD_FAILURE() << e.problem << ": read, but VAL refuses it";
                continue;
            }
            ++read;
            const std::string failure = round_trip_failure(d, p);
            if (failure.empty())
                ++round_trips;
            else
                ADD_FAILURE() << failure;
        } catch (const PddlError& err) {
            const bool located = err.where().line > 0 && err.where().column > 0 && !err.where().file.empty();
            if (e.val_reads)
                ADD_FAILURE() << "VAL reads it, plansim refuses: " << err.what();
            else if (!located)
                ADD_FAILURE() << "refused without a location: " << err.what();
            else
                ++refused;
        }
    }
    std::cout << "pddl-corpus: " << read << "/" << to_read << " pairs read, " << refused << "/" << to_refuse
              << " refused with a location, " << round_trips << "/" << read << " round-trip\n";
    EXPECT_EQ(to_read, 532u);
    EXPECT_EQ(to_refuse, 16u);
    EXPECT_EQ(read, to_read);
    EXPECT_EQ(refused, to_refuse);
    EXPECT_EQ(round_trips, read);
}

}  // namespace
}  // namespace plansim::pddl
