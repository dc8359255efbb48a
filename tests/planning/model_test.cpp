// pddl::load_model: the domain, the problem and the goals in one call, and a
// fault that says which of them it is in and where, as typed fields.
#include "planning/pddl/model.hpp"

#include <gtest/gtest.h>

#include <string>

#include "tests/planning/roads_fixture.hpp"

namespace {

using namespace plansim;
using pddl::ModelError;
using pddl::ModelPart;
using test_support::kRoadsDomain;

const char* kTriangle = R"((define (problem triangle) (:domain roads)
  (:objects a b c - place)
  (:init (at a) (road a b) (road b c) (road a c))
  (:goal (at c)))
)";

// The error load_model throws, or a failure when it throws none.
ModelError fault_of(const std::string& domain, const std::string& problem,
                    const std::vector<std::string>& goals) {
    try {
        pddl::load_model(domain, "domain.pddl", problem, "problem.pddl", goals);
    } catch (const ModelError& e) {
        return e;
    }
    ADD_FAILURE() << "the model loaded";
    return ModelError(ModelPart::Domain, pddl::PddlError({}, "none"));
}

TEST(LoadModel, ParsesTheDomainTheProblemAndEachGoal) {
    const pddl::Model m = pddl::load_model(kRoadsDomain, "domain.pddl", kTriangle, "problem.pddl",
                                           {"(at b)", "(and (at b) (at c))"});
    EXPECT_EQ(m.domain.name, "roads");
    EXPECT_EQ(m.problem.name, "triangle");
    EXPECT_EQ(m.problem.file, "problem.pddl");
    ASSERT_EQ(m.goals.size(), 2u);
    EXPECT_EQ(m.goals[0], pddl::parse_goals({"(at b)"}, m.domain, m.problem).at(0));
}

TEST(LoadModel, ADomainFaultNamesTheDomainAndWhere) {
    const ModelError e = fault_of(
        "(define (domain roads)\n  (:predicates (at ?p))\n  (:action go :effect (far)))", kTriangle, {});
    EXPECT_EQ(e.part(), ModelPart::Domain);
    EXPECT_EQ(e.part_name(), "domain");
    EXPECT_EQ(e.where().file, "domain.pddl");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_GT(e.where().column, 0);
    // what() is the parser's own "FILE:LINE:COL: message".
    EXPECT_EQ(std::string(e.what()),
              "domain.pddl:3:" + std::to_string(e.where().column) + ": " + e.message());
}

TEST(LoadModel, AProblemFaultNamesTheProblem) {
    const ModelError e = fault_of(kRoadsDomain,
                                  "(define (problem p) (:domain roads)\n  (:objects a - place)\n"
                                  "  (:init (at nowhere)) (:goal (at a)))",
                                  {});
    EXPECT_EQ(e.part(), ModelPart::Problem);
    EXPECT_EQ(e.part_name(), "problem");
    EXPECT_EQ(e.where().file, "problem.pddl");
    EXPECT_EQ(e.where().line, 3);
}

TEST(LoadModel, AGoalFaultNamesTheGoalByItsIndex) {
    const ModelError e = fault_of(kRoadsDomain, kTriangle, {"(at a)", "(at nowhere)"});
    EXPECT_EQ(e.part(), ModelPart::Goal);
    EXPECT_EQ(e.goal(), 1u);
    EXPECT_EQ(e.part_name(), "goals[1]");
    EXPECT_EQ(e.where().file, "goals[1]");
    EXPECT_EQ(e.where().line, 1);
    EXPECT_GT(e.where().column, 1);
    EXPECT_NE(e.message().find("nowhere"), std::string::npos) << e.what();
}

TEST(LoadModel, AFileThatCannotBeReadIsAFaultOfItsPart) {
    try {
        pddl::load_model_files(PLANSIM_SOURCE_DIR "/pddl/exam_reminder/domain.pddl",
                               "/nonexistent/problem.pddl");
        FAIL() << "the model loaded";
    } catch (const ModelError& e) {
        EXPECT_EQ(e.part(), ModelPart::Problem);
        EXPECT_EQ(e.where().file, "/nonexistent/problem.pddl");
        EXPECT_EQ(e.where().line, 0);
    }
}

}  // namespace
