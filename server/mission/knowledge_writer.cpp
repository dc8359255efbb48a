#include "server/mission/knowledge_writer.hpp"

#include "planning/pddl/printer.hpp"

namespace plansim::mission {
namespace {

std::string op_name(pddl::AssignOp op) {
    switch (op) {
        case pddl::AssignOp::Assign: return "assign";
        case pddl::AssignOp::Increase: return "increase";
        case pddl::AssignOp::Decrease: return "decrease";
        case pddl::AssignOp::ScaleUp: return "scale-up";
        case pddl::AssignOp::ScaleDown: return "scale-down";
    }
    return "?";
}

}  // namespace

nlohmann::json to_json(const state::Changes& changes) {
    nlohmann::json add = nlohmann::json::array(), del = nlohmann::json::array(),
                   numeric = nlohmann::json::array();
    for (const auto& a : changes.adds) add.push_back(pddl::to_pddl(a));
    for (const auto& d : changes.deletes) del.push_back(pddl::to_pddl(d));
    for (const auto& u : changes.numeric)
        numeric.push_back({{"fluent", pddl::to_pddl(u.fluent)}, {"op", op_name(u.op)}, {"value", u.value}});
    return {{"add", add}, {"delete", del}, {"numeric", numeric}};
}

KnowledgeWriter::KnowledgeWriter(knowledge::KnowledgeBase& kb, EventLog& log, const SimClock& clock)
    : kb_(kb), log_(log), clock_(clock), loop_thread_(std::this_thread::get_id()) {
    subscription_ = kb_.subscribe([this](const knowledge::Change& c) { on_change(c); });
}

KnowledgeWriter::~KnowledgeWriter() { kb_.unsubscribe(subscription_); }

void KnowledgeWriter::apply(const state::Changes& changes, const std::string& source) {
    if (changes.empty()) return;
    source_ = source;
    kb_.apply(changes);
    source_.clear();
}

void KnowledgeWriter::update(const knowledge::Update& update, const std::string& source) {
    source_ = source;
    try {
        kb_.update(update);
    } catch (...) {
        source_.clear();
        throw;
    }
    source_.clear();
}

void KnowledgeWriter::on_change(const knowledge::Change& change) {
    using Kind = knowledge::Change::Kind;
    if (change.kind == Kind::InstanceAdded || change.kind == Kind::InstanceRemoved) objects_changed_ = true;
    const bool ours = std::this_thread::get_id() == loop_thread_;
    nlohmann::json data = {{"change", change.describe()},
                           {"source", ours && !source_.empty() ? source_ : "exogenous"}};
    switch (change.kind) {
        case Kind::FactAdded:
        case Kind::FactRemoved:
        case Kind::FluentRemoved: data["fact"] = pddl::to_pddl(change.atom); break;
        case Kind::FluentSet:
            data["fluent"] = pddl::to_pddl(change.atom);
            data["value"] = change.value;
            break;
        case Kind::GoalAdded:
        case Kind::GoalRemoved: data["goal"] = pddl::to_pddl(change.goal); break;
        default: break;
    }
    log_.record(clock_.now(), std::string(knowledge::kind_name(change.kind)), std::move(data));
}

const state::Evaluator& KnowledgeWriter::evaluator() {
    if (objects_changed_.exchange(false) || !evaluator_) {
        objects_ = state::universe(kb_.domain(), kb_.problem());
        // VAL's tolerance, so that the loop judges numeric conditions as the validator does.
        evaluator_ = std::make_unique<state::Evaluator>(kb_.domain(), objects_, 0.0001);
    }
    return *evaluator_;
}

}  // namespace plansim::mission
