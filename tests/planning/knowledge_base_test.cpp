#include "planning/knowledge/knowledge_base.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <set>
#include <thread>

#include "knowledge_test_support.hpp"
#include "planning/pddl/printer.hpp"

namespace plansim::knowledge {
namespace {

using namespace test_support;
using pddl::Atom;
using pddl::Condition;
using Code = KnowledgeError::Code;

class KnowledgeBaseTest : public ::testing::Test {
protected:
    KnowledgeBaseTest() : kb(inline_domain(), inline_problem(inline_domain())) {}
    KnowledgeBase kb;
};

std::set<Name> as_set(const std::vector<Name>& v) { return {v.begin(), v.end()}; }

std::vector<std::string> texts(const std::vector<Atom>& atoms) {
    std::vector<std::string> out;
    for (const auto& a : atoms) out.push_back(pddl::to_pddl(a));
    return out;
}

// --- Domain services ----------------------------------------------------------

TEST_F(KnowledgeBaseTest, DomainNameTypesPredicatesFunctions) {
    EXPECT_EQ(kb.domain_name(), "rover");
    const auto types = kb.types();
    ASSERT_EQ(types.size(), 4u);
    auto find = [&](const Name& n) {
        return *std::find_if(types.begin(), types.end(), [&](const TypeInfo& t) { return t.name == n; });
    };
    EXPECT_EQ(find("waypoint").supertypes, std::vector<Name>{"place"});
    EXPECT_EQ(find("place").supertypes, std::vector<Name>{"object"});
    EXPECT_EQ(find("robot").supertypes, std::vector<Name>{"object"});
    EXPECT_EQ(kb.predicates().size(), 5u);
    EXPECT_EQ(kb.functions().size(), 2u);
    EXPECT_EQ(kb.predicate_details("ROBOT_AT").parameters.size(), 2u);
    try {
        kb.predicate_details("flying");
        FAIL();
    } catch (const KnowledgeError& e) {
        EXPECT_EQ(e.code(), Code::UnknownPredicate);
        EXPECT_EQ(code_name(e.code()), "unknown_predicate");
    }
}

TEST_F(KnowledgeBaseTest, OperatorsListsPlainAndDurativeActions) {
    EXPECT_EQ(kb.operators(), (std::vector<Name>{"notify", "recharge", "goto"}));
}

TEST_F(KnowledgeBaseTest, DurativeOperatorDetailsSplitByTimeIncludingNumericParts) {
    const OperatorDetails d = kb.operator_details("goto");
    EXPECT_TRUE(d.durative);
    EXPECT_EQ(d.parameters.size(), 3u);
    ASSERT_EQ(d.duration.size(), 1u);
    EXPECT_EQ(d.duration[0].value.kind, pddl::NumericExpr::Kind::Fluent);
    EXPECT_EQ(texts(d.at_start_conditions.positive), std::vector<std::string>{"(robot_at ?r ?from)"});
    ASSERT_EQ(d.at_start_conditions.comparisons.size(), 1u);
    EXPECT_EQ(pddl::to_pddl(d.at_start_conditions.comparisons[0]), "(>= (battery ?r) 5)");
    EXPECT_EQ(texts(d.over_all_conditions.positive), std::vector<std::string>{"(connected ?from ?to)"});
    EXPECT_EQ(texts(d.at_end_conditions.negative), std::vector<std::string>{"(notified ?to)"});
    EXPECT_EQ(texts(d.at_start_effects.del), std::vector<std::string>{"(robot_at ?r ?from)"});
    EXPECT_TRUE(d.at_start_effects.add.empty());
    EXPECT_EQ(texts(d.at_end_effects.add), (std::vector<std::string>{"(robot_at ?r ?to)", "(visited ?to)"}));
    ASSERT_EQ(d.at_end_effects.numeric.size(), 1u);
    EXPECT_EQ(d.at_end_effects.numeric[0].op, pddl::AssignOp::Decrease);
}

TEST_F(KnowledgeBaseTest, PlainOperatorDetailsConditionsAtStartEffectsAtEnd) {
    const OperatorDetails n = kb.operator_details("notify");
    EXPECT_FALSE(n.durative);
    EXPECT_EQ(n.at_start_conditions.positive.size(), 2u);
    EXPECT_EQ(texts(n.at_start_conditions.negative), std::vector<std::string>{"(notified ?p)"});
    EXPECT_TRUE(n.over_all_conditions.empty());
    EXPECT_TRUE(n.at_start_effects.empty());
    EXPECT_EQ(texts(n.at_end_effects.add), std::vector<std::string>{"(notified ?p)"});

    const OperatorDetails r = kb.operator_details("recharge");
    EXPECT_EQ(r.at_end_effects.numeric.size(), 1u);
    ASSERT_EQ(r.at_end_effects.other.size(), 1u);  // the forall/when, whole
    EXPECT_EQ(r.at_end_effects.other[0].kind, pddl::Effect::Kind::Forall);
    EXPECT_THROW(kb.operator_details("fly"), KnowledgeError);
}

// --- State services -----------------------------------------------------------

TEST_F(KnowledgeBaseTest, InstancesIncludeSubtypesAndConstants) {
    EXPECT_EQ(kb.instances("robot"), std::vector<Name>{"kenny"});
    EXPECT_EQ(as_set(kb.instances("place")), (std::set<Name>{"wp1", "wp2", "lab", "base"}));
    EXPECT_EQ(as_set(kb.instances("waypoint")), (std::set<Name>{"wp1", "wp2", "base"}));
    EXPECT_EQ(kb.instances().size(), 5u);
    try {
        kb.instances("vehicle");
        FAIL();
    } catch (const KnowledgeError& e) {
        EXPECT_EQ(e.code(), Code::UnknownType);
    }
}

TEST_F(KnowledgeBaseTest, PropositionsWithWildcards) {
    EXPECT_EQ(kb.propositions().size(), 5u);
    EXPECT_EQ(texts(kb.propositions("robot_at")), std::vector<std::string>{"(robot_at kenny base)"});
    EXPECT_EQ(texts(kb.propositions("connected", {"wp1"})), std::vector<std::string>{"(connected wp1 wp2)"});
    EXPECT_EQ(texts(kb.propositions("connected", {"_", "LAB"})),
              std::vector<std::string>{"(connected wp2 lab)"});
    EXPECT_EQ(kb.propositions("connected", {"", ""}).size(), 3u);
    EXPECT_EQ(kb.propositions("", {"kenny"}).size(), 1u);  // any predicate
    EXPECT_TRUE(kb.propositions("notified").empty());
    try {
        kb.propositions("connected", {"a", "b", "c"});
        FAIL();
    } catch (const KnowledgeError& e) {
        EXPECT_EQ(e.code(), Code::WrongArity);
    }
    EXPECT_THROW(kb.propositions("flying"), KnowledgeError);
}

TEST_F(KnowledgeBaseTest, FunctionValuesWithWildcards) {
    EXPECT_EQ(kb.function_values().size(), 4u);
    const auto battery = kb.function_values("battery");
    ASSERT_EQ(battery.size(), 1u);
    EXPECT_EQ(battery[0].value, 80.0);
    EXPECT_EQ(kb.function_values("distance", {"_", "wp2"}).size(), 1u);
    EXPECT_EQ(kb.function_values("distance", {"base"}).size(), 1u);
    try {
        kb.function_values("speed");
        FAIL();
    } catch (const KnowledgeError& e) {
        EXPECT_EQ(e.code(), Code::UnknownFunction);
    }
}

TEST_F(KnowledgeBaseTest, GoalsOpenGoalsMetricAndTimedLiterals) {
    EXPECT_EQ(kb.goals().size(), 3u);
    const auto open = kb.goals_open();  // (visited base) holds already
    ASSERT_EQ(open.size(), 2u);
    EXPECT_EQ(pddl::to_pddl(open[0]), "(notified wp1)");
    EXPECT_EQ(pddl::to_pddl(open[1]), "(notified lab)");
    ASSERT_TRUE(kb.metric());
    EXPECT_TRUE(kb.metric()->minimize);
    const auto timed = kb.timed_knowledge();
    ASSERT_EQ(timed.size(), 2u);
    EXPECT_EQ(timed[0].time, 50.0);
    EXPECT_TRUE(timed[0].positive);
    EXPECT_FALSE(timed[1].positive);
}

TEST_F(KnowledgeBaseTest, QueryStateFromText) {
    const QueryResult yes = kb.query_state(
        std::vector<std::string>{"(robot_at kenny base)", "(not (visited wp2))", "(>= (battery kenny) 10)"});
    EXPECT_TRUE(yes.all_true);
    EXPECT_EQ(yes.results, (std::vector<bool>{true, true, true}));
    EXPECT_TRUE(yes.false_items.empty());

    const QueryResult no = kb.query_state(std::vector<std::string>{
        "(robot_at kenny base)", "(visited wp1)", "(< (battery kenny) 10)", "(not (visited base))"});
    EXPECT_FALSE(no.all_true);
    EXPECT_EQ(no.results, (std::vector<bool>{true, false, false, false}));
    ASSERT_EQ(no.false_items.size(), 3u);
    EXPECT_EQ(pddl::to_pddl(no.false_items[0]), "(visited wp1)");
    EXPECT_EQ(pddl::to_pddl(no.false_items[1]), "(< (battery kenny) 10)");
}

TEST_F(KnowledgeBaseTest, QueryStateFromConditionsAndQuantifiers) {
    Condition all_connected = kb.parse_condition("(exists (?p - place) (connected ?p lab))");
    const QueryResult r =
        kb.query_state(std::vector<Condition>{fact_condition(atom("VISITED", {"BASE"})), all_connected,
                                              kb.parse_condition("(forall (?p - waypoint) (visited ?p))")});
    EXPECT_EQ(r.results, (std::vector<bool>{true, true, false}));
    EXPECT_TRUE(kb.query_state(std::vector<Condition>{}).all_true);
}

TEST_F(KnowledgeBaseTest, QueryStateRejectsItemsThatDoNotFitTheDomain) {
    try {
        kb.query_state(std::vector<std::string>{"(robot_at kenny wp9)"});
        FAIL();
    } catch (const KnowledgeError& e) {
        EXPECT_EQ(e.code(), Code::Pddl);
        EXPECT_NE(std::string(e.what()).find("wp9"), std::string::npos) << e.what();
    }
    try {
        kb.query_state(std::vector<Condition>{fact_condition(atom("flying", {"kenny"}))});
        FAIL();
    } catch (const KnowledgeError& e) {
        EXPECT_EQ(e.code(), Code::UnknownPredicate);
    }
    EXPECT_THROW(kb.query_state(std::vector<std::string>{"(robot_at kenny"}), KnowledgeError);
}

TEST_F(KnowledgeBaseTest, StateAndProblemSnapshots) {
    const state::State s = kb.state();
    EXPECT_EQ(s.facts.size(), 5u);
    EXPECT_EQ(s.fluents.size(), 4u);
    const pddl::Problem p = kb.problem();
    EXPECT_EQ(p.name, "mission");
    EXPECT_EQ(p.domain_name, "rover");
    EXPECT_EQ(p.objects.size(), 4u);  // the constant is the domain's
    EXPECT_EQ(p.init.size(), 5u);
    EXPECT_EQ(p.goal.children.size(), 3u);
    EXPECT_EQ(p.timed_literals.size(), 2u);
    EXPECT_EQ(kb.revision(), 0u);
}

// --- Updates ------------------------------------------------------------------

TEST_F(KnowledgeBaseTest, AddAndRemoveFactsByAtomAndText) {
    kb.add_fact(atom("visited", {"wp1"}));
    kb.add_fact("(Notified WP1)");
    EXPECT_TRUE(kb.state().holds(atom("visited", {"wp1"})));
    EXPECT_TRUE(kb.state().holds(atom("notified", {"wp1"})));
    kb.remove_fact("(visited wp1)");
    EXPECT_FALSE(kb.state().holds(atom("visited", {"wp1"})));
    kb.remove_fact(atom("visited", {"wp1"}));  // absent: nothing to do, no error
    EXPECT_EQ(kb.revision(), 3u);
}

TEST_F(KnowledgeBaseTest, SetFluentsAndTheirOperators) {
    kb.set_fluent(atom("battery", {"kenny"}), 42.5);
    EXPECT_EQ(kb.state().value(atom("battery", {"kenny"})), 42.5);
    kb.update(Update::set_fluent(atom("battery", {"kenny"}), 2.5, pddl::AssignOp::Increase));
    EXPECT_EQ(kb.state().value(atom("battery", {"kenny"})), 45.0);
    kb.set_fluent(atom("distance", {"lab", "wp2"}), 3);
    EXPECT_EQ(kb.function_values("distance").size(), 4u);
    kb.remove_fluent(atom("distance", {"lab", "wp2"}));
    EXPECT_EQ(kb.function_values("distance").size(), 3u);
}

TEST_F(KnowledgeBaseTest, GoalsMetricAndTimedLiteralUpdates) {
    kb.add_goal("(and (notified wp2) (visited wp2))");  // each conjunct its own goal
    EXPECT_EQ(kb.goals().size(), 5u);
    kb.remove_goal("(visited wp2)");
    EXPECT_EQ(kb.goals().size(), 4u);
    kb.add_goal("(notified wp2)");  // present already
    EXPECT_EQ(kb.goals().size(), 4u);
    kb.remove_metric();
    EXPECT_FALSE(kb.metric());
    pddl::Metric m;
    m.minimize = false;
    m.expression = pddl::NumericExpr::fluent(atom("battery", {"kenny"}));
    kb.set_metric(m);
    EXPECT_EQ(kb.metric(), m);
    kb.add_timed_literal({20, atom("door_open", {"lab"}), true});
    EXPECT_EQ(kb.timed_knowledge().size(), 3u);
    kb.remove_timed_literal({50, atom("door_open", {"lab"}), true});
    EXPECT_EQ(kb.timed_knowledge().size(), 2u);
}

TEST_F(KnowledgeBaseTest, AddInstanceThenUseIt) {
    kb.add_instance("wp3", "waypoint");
    EXPECT_EQ(as_set(kb.instances("waypoint")), (std::set<Name>{"wp1", "wp2", "wp3", "base"}));
    kb.add_fact("(connected wp2 wp3)");
    kb.add_goal("(visited wp3)");
    EXPECT_EQ(kb.goals_open().size(), 3u);
}

// Every rejected update must leave everything as it was.
struct Rejection {
    const char* what;
    Code code;
    std::function<void(KnowledgeBase&)> update;
};

TEST_F(KnowledgeBaseTest, EveryRejectedUpdateLeavesTheKnowledgeBaseUnchanged) {
    pddl::Metric bad_metric;
    bad_metric.expression = pddl::NumericExpr::fluent(atom("speed", {"kenny"}));
    const std::vector<Rejection> cases = {
        {"unknown predicate", Code::UnknownPredicate, [](auto& k) { k.add_fact(atom("flying", {"kenny"})); }},
        {"wrong arity", Code::WrongArity, [](auto& k) { k.add_fact(atom("robot_at", {"kenny"})); }},
        {"unknown object", Code::UnknownObject, [](auto& k) { k.add_fact(atom("visited", {"wp9"})); }},
        {"wrong type", Code::WrongType, [](auto& k) { k.add_fact(atom("visited", {"kenny"})); }},
        {"subtype slot", Code::WrongType, [](auto& k) { k.add_fact(atom("door_open", {"wp1"})); }},
        {"variable in a fact", Code::NotGround, [](auto& k) { k.add_fact(atom("visited", {"?p"})); }},
        {"remove unknown predicate", Code::UnknownPredicate,
         [](auto& k) { k.remove_fact(atom("flying", {"kenny"})); }},
        {"remove with unknown object", Code::UnknownObject,
         [](auto& k) { k.remove_fact(atom("visited", {"wp9"})); }},
        {"duplicate instance", Code::DuplicateInstance, [](auto& k) { k.add_instance("wp1", "waypoint"); }},
        {"instance named as a constant", Code::DuplicateInstance,
         [](auto& k) { k.add_instance("base", "waypoint"); }},
        {"instance of unknown type", Code::UnknownType, [](auto& k) { k.add_instance("car1", "car"); }},
        {"instance with a bad name", Code::Invalid, [](auto& k) { k.add_instance("wp 3", "waypoint"); }},
        {"remove unknown instance", Code::UnknownObject, [](auto& k) { k.remove_instance("wp9"); }},
        {"remove a constant", Code::Invalid, [](auto& k) { k.remove_instance("base"); }},
        {"unknown function", Code::UnknownFunction,
         [](auto& k) { k.set_fluent(atom("speed", {"kenny"}), 1); }},
        {"fluent of wrong type", Code::WrongType, [](auto& k) { k.set_fluent(atom("battery", {"wp1"}), 1); }},
        {"fluent arity", Code::WrongArity, [](auto& k) { k.set_fluent(atom("distance", {"wp1"}), 1); }},
        {"non-finite value", Code::Invalid,
         [](auto& k) { k.set_fluent(atom("battery", {"kenny"}), 1.0 / 0.0); }},
        {"increase undefined", Code::Invalid,
         [](auto& k) {
             k.update(Update::set_fluent(atom("distance", {"lab", "base"}), 1, pddl::AssignOp::Increase));
         }},
        {"scale down by zero", Code::Invalid,
         [](auto& k) {
             k.update(Update::set_fluent(atom("battery", {"kenny"}), 0, pddl::AssignOp::ScaleDown));
         }},
        {"goal with unknown object", Code::UnknownObject,
         [](auto& k) { k.add_goal(fact_condition(atom("visited", {"wp9"}))); }},
        {"goal from bad text", Code::Pddl, [](auto& k) { k.add_goal("(visited wp9)"); }},
        {"fact from bad text", Code::Pddl, [](auto& k) { k.add_fact("(visited ?p)"); }},
        {"timed goal", Code::Invalid,
         [](auto& k) {
             Condition t;
             t.kind = Condition::Kind::Timed;
             t.children = {fact_condition(atom("visited", {"wp1"}))};
             k.add_goal(t);
         }},
        {"metric over unknown function", Code::UnknownFunction, [&](auto& k) { k.set_metric(bad_metric); }},
        {"timed literal of unknown object", Code::UnknownObject,
         [](auto& k) {
             k.add_timed_literal({5, atom("door_open", {"kitchen"}), true});
         }},
        {"timed literal at a negative time", Code::Invalid,
         [](auto& k) {
             k.add_timed_literal({-5, atom("door_open", {"lab"}), true});
         }},
    };
    const pddl::Problem before = kb.problem();
    const state::State state_before = kb.state();
    int notified = 0;
    kb.subscribe([&](const Change&) { ++notified; });
    for (const auto& c : cases) {
        try {
            c.update(kb);
            ADD_FAILURE() << c.what << ": accepted";
        } catch (const KnowledgeError& e) {
            EXPECT_EQ(e.code(), c.code) << c.what << ": " << e.what();
            EXPECT_FALSE(std::string(e.what()).empty());
        }
        EXPECT_EQ(kb.problem(), before) << c.what;
        EXPECT_EQ(kb.state(), state_before) << c.what;
        EXPECT_EQ(kb.revision(), 0u) << c.what;
    }
    EXPECT_EQ(notified, 0);
}

TEST_F(KnowledgeBaseTest, ErrorMessagesNameWhatIsWrong) {
    auto message = [&](const std::function<void()>& f) {
        try {
            f();
        } catch (const KnowledgeError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(message([&] { kb.add_fact(atom("visited", {"kenny"})); }),
              "'kenny' is a robot, not a place, in (visited kenny)");
    EXPECT_EQ(message([&] { kb.add_fact(atom("robot_at", {"kenny"})); }),
              "'robot_at' takes 2 argument(s), not 1, in (robot_at kenny)");
    EXPECT_EQ(message([&] { kb.add_instance("wp1", "room"); }),
              "duplicate instance 'wp1' (already a waypoint)");
}

TEST_F(KnowledgeBaseTest, BatchIsAllOrNothing) {
    const pddl::Problem before = kb.problem();
    const std::vector<Update> bad = {
        Update::add_instance("wp3", "waypoint"),
        Update::add_fact(atom("connected", {"wp2", "wp3"})),
        Update::add_fact(atom("visited", {"wp9"})),
    };
    try {
        kb.update_array(bad);
        FAIL();
    } catch (const KnowledgeError& e) {
        EXPECT_EQ(e.code(), Code::UnknownObject);
        EXPECT_NE(std::string(e.what()).find("update 3 of 3"), std::string::npos) << e.what();
    }
    EXPECT_EQ(kb.problem(), before);
    EXPECT_TRUE(kb.instances("waypoint").size() == 3u);

    std::vector<Change> seen;
    kb.subscribe([&](const Change& c) { seen.push_back(c); });
    kb.update_array({Update::add_instance("wp3", "waypoint"),
                     Update::add_fact(atom("connected", {"wp2", "wp3"})),
                     Update::add_goal(fact_condition(atom("visited", {"wp3"})))});
    ASSERT_EQ(seen.size(), 3u);
    EXPECT_EQ(seen[0].kind, Change::Kind::InstanceAdded);
    EXPECT_EQ(seen[1].kind, Change::Kind::FactAdded);
    EXPECT_EQ(seen[2].kind, Change::Kind::GoalAdded);
    EXPECT_EQ(seen[2].revision, 3u);
    EXPECT_EQ(kb.revision(), 3u);
}

TEST_F(KnowledgeBaseTest, RemovingAnInstanceRemovesEverythingThatMentionsIt) {
    kb.add_goal("(notified lab)");
    kb.add_fact("(door_open lab)");
    pddl::Metric m;
    m.expression = pddl::NumericExpr::fluent(atom("distance", {"wp2", "lab"}));
    kb.set_metric(m);
    std::vector<Change> seen;
    kb.subscribe([&](const Change& c) { seen.push_back(c); });
    kb.remove_instance("lab");
    EXPECT_TRUE(kb.propositions("", {"_", "lab"}).empty());
    EXPECT_TRUE(kb.propositions("door_open").empty());
    EXPECT_TRUE(kb.function_values("distance", {"wp2", "lab"}).empty());
    EXPECT_EQ(kb.goals().size(), 2u);
    EXPECT_TRUE(kb.timed_knowledge().empty());
    EXPECT_FALSE(kb.metric());
    EXPECT_TRUE(kb.instances("room").empty());
    std::multiset<Change::Kind> kinds;
    for (const auto& c : seen) kinds.insert(c.kind);
    EXPECT_EQ(kinds.count(Change::Kind::FactRemoved), 2u);
    EXPECT_EQ(kinds.count(Change::Kind::FluentRemoved), 1u);
    EXPECT_EQ(kinds.count(Change::Kind::GoalRemoved), 1u);
    EXPECT_EQ(kinds.count(Change::Kind::TimedLiteralRemoved), 2u);
    EXPECT_EQ(kinds.count(Change::Kind::MetricRemoved), 1u);
    ASSERT_FALSE(seen.empty());
    EXPECT_EQ(seen.back().kind, Change::Kind::InstanceRemoved);
    EXPECT_EQ(seen.back().describe(), "instance removed lab - room");
    // The rest still works, and the name is free again.
    kb.add_instance("lab", "room");
    EXPECT_TRUE(kb.propositions("", {"_", "lab"}).empty());
}

TEST_F(KnowledgeBaseTest, ChangeLogReportsEachAppliedChangeOnce) {
    std::vector<std::string> log;
    const int id = kb.subscribe([&](const Change& c) { log.push_back(c.describe()); });
    kb.add_fact("(visited wp1)");
    kb.add_fact("(visited wp1)");  // holds already: no change
    kb.set_fluent(atom("battery", {"kenny"}), 50);
    kb.set_fluent(atom("battery", {"kenny"}), 50);
    kb.remove_fact("(visited wp1)");
    kb.add_goal("(visited wp2)");
    kb.remove_goal("(visited wp2)");
    kb.add_timed_literal({7, atom("door_open", {"lab"}), false});
    kb.unsubscribe(id);
    kb.add_fact("(visited wp2)");
    EXPECT_EQ(log, (std::vector<std::string>{"fact added (visited wp1)", "fluent set (= (battery kenny) 50)",
                                             "fact removed (visited wp1)", "goal added (visited wp2)",
                                             "goal removed (visited wp2)",
                                             "timed literal added (at 7 (not (door_open lab)))"}));
    EXPECT_EQ(kind_name(Change::Kind::FluentSet), "fluent_set");
}

TEST_F(KnowledgeBaseTest, ObserversMayReadTheKnowledgeBase) {
    bool seen_inside = false;
    kb.subscribe([&](const Change&) { seen_inside = kb.state().holds(atom("visited", {"wp1"})); });
    kb.add_fact("(visited wp1)");
    EXPECT_TRUE(seen_inside);
    kb.subscribe([](const Change&) { throw std::runtime_error("observer bug"); });
    EXPECT_NO_THROW(kb.add_fact("(visited wp2)"));
    EXPECT_TRUE(kb.state().holds(atom("visited", {"wp2"})));
}

TEST_F(KnowledgeBaseTest, ApplyEffectsOfAHappening) {
    // The effects the evaluator computes for goto's end, applied at once.
    const auto universe = state::universe(kb.domain(), kb.problem());
    const state::Evaluator eval(kb.domain(), universe);
    const auto* go = kb.domain().find_durative_action("goto");
    state::Phase start{pddl::TimeSpec::AtStart, 10.0, nullptr};
    state::Phase end{pddl::TimeSpec::AtEnd, 10.0, nullptr};
    const state::Bindings b{{"?r", "kenny"}, {"?from", "base"}, {"?to", "wp1"}};
    kb.apply(eval.effects(go->effect, kb.state(), b, start));
    EXPECT_TRUE(kb.propositions("robot_at").empty());
    kb.apply(eval.effects(go->effect, kb.state(), b, end));
    EXPECT_EQ(texts(kb.propositions("robot_at")), std::vector<std::string>{"(robot_at kenny wp1)"});
    EXPECT_EQ(kb.state().value(atom("battery", {"kenny"})), 75.0);

    // Deleted and added in one happening: true afterwards, as in PDDL 2.1.
    state::Changes both;
    both.deletes = {atom("visited", {"wp1"})};
    both.adds = {atom("visited", {"wp1"})};
    kb.apply(both);
    EXPECT_TRUE(kb.state().holds(atom("visited", {"wp1"})));

    state::Changes bad;
    bad.adds = {atom("visited", {"wp2"})};
    bad.numeric = {{atom("distance", {"lab", "lab"}), pddl::AssignOp::Increase, 1.0}};
    EXPECT_THROW(kb.apply(bad), KnowledgeError);
    EXPECT_FALSE(kb.state().holds(atom("visited", {"wp2"})));
}

TEST_F(KnowledgeBaseTest, ClearFactsGoalsAndEverything) {
    kb.clear_goals();
    EXPECT_TRUE(kb.goals().empty());
    EXPECT_EQ(kb.propositions().size(), 5u);
    kb.clear_facts();
    EXPECT_TRUE(kb.propositions().empty());
    EXPECT_TRUE(kb.function_values().empty());
    EXPECT_TRUE(kb.timed_knowledge().empty());
    EXPECT_EQ(kb.instances().size(), 5u);
    kb.add_goal("(visited wp1)");
    kb.clear();
    EXPECT_EQ(kb.instances(), std::vector<Name>{"base"});  // the constant stays
    EXPECT_TRUE(kb.goals().empty());
    EXPECT_FALSE(kb.metric());
    kb.add_instance("kenny", "robot");  // usable afterwards
    kb.add_fact("(robot_at kenny base)");
    EXPECT_EQ(kb.propositions().size(), 1u);
}

TEST_F(KnowledgeBaseTest, NamesAreCaseInsensitive) {
    kb.add_instance("WP3", "WayPoint");
    kb.add_fact(atom("Visited", {"Wp3"}));
    EXPECT_TRUE(kb.state().holds(atom("visited", {"wp3"})));
    EXPECT_EQ(kb.propositions("VISITED", {"WP3"}).size(), 1u);
    EXPECT_EQ(kb.operator_details("GOTO").name, "goto");
}

TEST(KnowledgeBase, EmptyKnowledgeBaseFromADomainAlone) {
    KnowledgeBase kb(inline_domain());
    EXPECT_EQ(kb.instances(), std::vector<Name>{"base"});
    EXPECT_TRUE(kb.goals().empty());
    kb.add_instance("kenny", "robot");
    kb.add_fact("(robot_at kenny base)");
    EXPECT_TRUE(kb.query_state(std::vector<std::string>{"(robot_at kenny base)"}).all_true);
}

TEST(KnowledgeBase, LoadingAProblemThatDoesNotFitTheDomainFails) {
    const pddl::Domain d = inline_domain();
    pddl::Problem p = inline_problem(d);
    p.init.push_back(atom("visited", {"nowhere"}));
    try {
        KnowledgeBase kb(d, p);
        FAIL();
    } catch (const KnowledgeError& e) {
        EXPECT_EQ(e.code(), Code::UnknownObject);
        EXPECT_NE(std::string(e.what()).find("problem mission"), std::string::npos);
    }
}

TEST(KnowledgeBase, ConcurrentReadersAndAWriter) {
    KnowledgeBase kb(inline_domain(), inline_problem(inline_domain()));
    std::atomic<bool> done{false};
    std::atomic<long> reads{0};
    std::thread reader([&] {
        while (!done) {
            const auto s = kb.state();
            const auto r = kb.query_state(std::vector<std::string>{"(visited wp1)"});
            // A fact and the query can only disagree across a write, never inside one snapshot.
            EXPECT_EQ(r.results.size(), 1u);
            EXPECT_TRUE(s.holds(atom("robot_at", {"kenny", "base"})));
            ++reads;
        }
    });
    int writes = 0;
    // Until the reader has overlapped a good many writes (it may start late).
    for (; writes < 300 || reads < 100; ++writes) {
        kb.add_fact("(visited wp1)");
        kb.update_array({Update::remove_fact(atom("visited", {"wp1"})),
                         Update::set_fluent(atom("battery", {"kenny"}), writes)});
    }
    done = true;
    reader.join();
    EXPECT_EQ(kb.revision(), 3u * static_cast<unsigned>(writes));
}

// --- The scenario and benchmarks ----------------------------------------------

TEST(KnowledgeBaseFiles, ExamReminder) {
    const auto dir = exam_reminder_dir();
    if (!std::filesystem::exists(dir / "domain.pddl")) GTEST_SKIP() << "no " << dir;
    const pddl::Domain d = pddl::read_domain_file((dir / "domain.pddl").string());
    const pddl::Problem p = pddl::read_problem_file((dir / "problem.pddl").string(), d);
    KnowledgeBase kb(d, p);
    EXPECT_EQ(kb.domain_name(), "exam_reminder");
    EXPECT_EQ(kb.instances("robot"), std::vector<Name>{"kenny"});
    EXPECT_EQ(kb.instances("waypoint").size(), 6u);
    EXPECT_TRUE(kb.query_state(std::vector<std::string>{"(robot_at kenny wp0)"}).all_true);
    EXPECT_EQ(kb.goals_open().size(), 5u);
    const OperatorDetails go = kb.operator_details("goto_waypoint");
    EXPECT_EQ(go.at_start_effects.del.size(), 1u);
    EXPECT_EQ(go.at_end_effects.add.size(), 2u);
    // A robot's visit, as the controllers will report it.
    kb.update_array({Update::remove_fact(atom("robot_at", {"kenny", "wp0"})),
                     Update::add_fact(atom("robot_at", {"kenny", "wp1"})),
                     Update::add_fact(atom("visited", {"wp1"})),
                     Update::add_fact(atom("notified", {"wp1"}))});
    EXPECT_EQ(kb.goals_open().size(), 4u);
}

TEST(KnowledgeBaseFiles, BenchmarksLoadAndAnswer) {
    const auto root = benchmarks_dir();
    if (!std::filesystem::exists(root)) GTEST_SKIP() << "no " << root;
    int checked = 0;
    for (const char* name :
         {"tiny-robot", "rosplan-turtlebot", "driverlog-time-2002", "zenotravel-time-2002"}) {
        const auto dir = root / name;
        if (!std::filesystem::exists(benchmark_problem(dir, 1))) continue;
        SCOPED_TRACE(name);
        const pddl::Domain d = pddl::read_domain_file(benchmark_domain(dir, 1).string());
        const pddl::Problem p = pddl::read_problem_file(benchmark_problem(dir, 1).string(), d);
        KnowledgeBase kb(d, p);
        EXPECT_EQ(kb.propositions().size(), std::set<Atom>(p.init.begin(), p.init.end()).size());
        EXPECT_EQ(kb.function_values().size(), p.init_fluents.size());
        size_t objects = 0;
        for (const auto& o : p.objects) objects += d.find_constant(o.name) ? 0 : 1;
        EXPECT_EQ(kb.instances().size(), objects + d.constants.size());
        std::vector<Condition> init;
        for (const auto& a : p.init) init.push_back(fact_condition(a));
        EXPECT_TRUE(kb.query_state(init).all_true);
        EXPECT_EQ(kb.operators().size(), d.actions.size() + d.durative_actions.size());
        for (const auto& op : kb.operators()) EXPECT_EQ(kb.operator_details(op).name, op);
        ++checked;
    }
    EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace plansim::knowledge
