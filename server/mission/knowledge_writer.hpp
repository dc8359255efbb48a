// The loop's one way to change its knowledge base: every change becomes a
// fact_added / fact_removed / fluent_set / ... event naming its source (a
// controller, a sensor, a timed literal), and a change someone else posts
// while the mission runs (the HTTP API's knowledge-base services) is recorded
// as "exogenous". It also keeps the evaluator the controllers judge
// conditions with, rebuilt when instances change.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning/knowledge/knowledge_base.hpp"
#include "planning/state/state.hpp"
#include "server/mission/events.hpp"
#include "server/mission/sim_clock.hpp"

namespace plansim::mission {

class KnowledgeWriter {
public:
    // Changes made on the constructing thread are the loop's; others are exogenous.
    KnowledgeWriter(knowledge::KnowledgeBase& kb, EventLog& log, const SimClock& clock);
    ~KnowledgeWriter();
    KnowledgeWriter(const KnowledgeWriter&) = delete;
    KnowledgeWriter& operator=(const KnowledgeWriter&) = delete;

    knowledge::KnowledgeBase& kb() { return kb_; }
    const pddl::Domain& domain() const { return kb_.domain(); }

    // Applies the effects of a happening on behalf of `source`.
    void apply(const state::Changes& changes, const std::string& source);
    void update(const knowledge::Update& update, const std::string& source);

    // The evaluator over the knowledge base's current objects (loop thread only).
    const state::Evaluator& evaluator();

private:
    void on_change(const knowledge::Change& change);

    knowledge::KnowledgeBase& kb_;
    EventLog& log_;
    const SimClock& clock_;
    const std::thread::id loop_thread_;
    std::string source_;  // of the loop's change being applied
    int subscription_ = 0;
    std::atomic<bool> objects_changed_{true};
    std::vector<pddl::TypedName> objects_;
    std::unique_ptr<state::Evaluator> evaluator_;
};

// {"add": [...], "delete": [...], "numeric": [...]}: what a happening applied, for events.
nlohmann::json to_json(const state::Changes& changes);

}  // namespace plansim::mission
