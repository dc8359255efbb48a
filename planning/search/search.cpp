#include "planning/search/search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <queue>
#include <random>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "planning/heuristic/landmarks.hpp"
#include "planning/heuristic/relaxed_plan.hpp"

namespace plansim::search {
namespace {

using heuristic::Evaluation;
using heuristic::kDeadEnd;
using temporal::RunningAction;
using temporal::Snap;
using temporal::SnapApplier;
using temporal::SnapKind;
using temporal::TemporalState;
using Clock = std::chrono::steady_clock;

// Evaluations one hill-climbing step may spend looking for a better state,
// and in a task without time, the actions and facts those evaluations may
// walk in all (see plateau_limit).
constexpr size_t kPlateauLimit = 50000;
constexpr size_t kPlateauWork = 150'000'000;
// Starts that destroy what the relaxed plan needs which an eager climb tries
// before ending anything.
constexpr int kEagerDestructiveStarts = 1;
// Hill-climbs of the improvement phase, at most.
constexpr int kMaxClimbs = 64;
// Turns the helpful list of the deferred search gets after each new best
// value (Fast Downward's default boost).
constexpr int kBoost = 1000;

// Type-based exploration (Xie, Müller and Holte 2014): successors wait in
// buckets by their parent's type (FF value and depth), and each pop takes a
// bucket at random, then an entry in it at random. Where FF's value leads
// into a region it cannot tell from the way out, this list keeps drawing
// from the other values and depths the search has seen.
class TypeBuckets {
public:
    using Type = std::pair<int, int>;
    using Entry = std::pair<size_t, Snap>;  // parent node, snap

    void push(Type type, Entry entry) {
        auto [it, added] = index_.try_emplace(type, buckets_.size());
        if (added) buckets_.emplace_back(type, std::vector<Entry>{});
        buckets_[it->second].second.push_back(entry);
    }

    bool empty() const { return buckets_.empty(); }

    Entry pop(std::mt19937_64& random) {
        const size_t b = std::uniform_int_distribution<size_t>(0, buckets_.size() - 1)(random);
        auto& entries = buckets_[b].second;
        const size_t e = std::uniform_int_distribution<size_t>(0, entries.size() - 1)(random);
        std::swap(entries[e], entries.back());
        const Entry out = entries.back();
        entries.pop_back();
        if (entries.empty()) {
            index_.erase(buckets_[b].first);
            if (b + 1 != buckets_.size()) {
                buckets_[b] = std::move(buckets_.back());
                index_[buckets_[b].first] = b;
            }
            buckets_.pop_back();
        }
        return out;
    }

private:
    std::map<Type, size_t> index_;  // type -> its bucket
    std::vector<std::pair<Type, std::vector<Entry>>> buckets_;
};

struct Node {
    TemporalState state;
    std::vector<Snap> helpful;  // from its evaluation, for its expansion
};

struct SearchSpace {
    std::vector<Node> nodes;
    std::unordered_map<size_t, std::vector<size_t>> by_situation;  // situation hash -> nodes
};

// Why a search stopped before it finished, if it did.
enum class Stop { None, Timeout, Memory, Cancel };

// Freeing millions of states takes seconds: when the search was stopped,
// that is left to another thread, so a cancel returns at once.
struct Release {
    SearchSpace& space;
    const Stop& stop;
    ~Release() {
        if (stop == Stop::None || space.nodes.size() < 10000) return;
        std::thread([doomed = std::make_unique<SearchSpace>(std::move(space))] {}).detach();
    }
};

// Which hill-climb to run. The defaults are the first plan's climbs; the
// improvement phase varies the order and the steepness from climb to climb,
// and bounds each by the best plan and by its effort.
struct ClimbOptions {
    bool eager_starts = false;            // rank helpful starts before ends (see rank)
    bool steepest = false;                // to the best improving child, not the first
    double bound = grounding::kInfinity;  // cut states that end this late
    size_t evaluation_cap = SIZE_MAX;     // give up once the search has evaluated this many states
};

class Search {
public:
    Search(const grounding::Task& task, const SearchLimits& limits,
           const std::function<bool(const FoundPlan&)>& accept)
        : task_(task),
          limits_(limits),
          accept_(accept),
          applier_(task),
          heuristic_(task),
          variables_read_(grounding::variables_read(task)),
          all_variables_(task.variables.size(), 1),
          random_(limits.seed),
          started_(Clock::now()) {}

    SearchResult run() {
        const TemporalState init = applier_.initial_state();
        // Soonest achievers serve makespan; a metric of costs wants FF's.
        const bool timed = time_metric();
        heuristic_.set_time_aware(timed);
        const Evaluation e = evaluate(init);
        if (e.value == kDeadEnd) return finish(SearchOutcome::ProvenUnsolvable);
        if (has_time())
            climb_then_search(init, e, timed);
        else
            deferred_search(init, e, timed);
        if (!result_.plans.empty() && limits_.improve && stop_ == Stop::None) improve(init, e);
        if (!result_.plans.empty()) return finish(SearchOutcome::Solved);
        switch (stop_) {
            case Stop::Timeout: return finish(SearchOutcome::Timeout);
            case Stop::Memory: return finish(SearchOutcome::OutOfMemory);
            case Stop::Cancel: return finish(SearchOutcome::Cancelled);
            case Stop::None: break;
        }
        return finish(SearchOutcome::Exhausted);
    }

private:
    // With time: hill-climbing on the time-aware heuristic, which gives more
    // parallel plans; where it gets stuck, FF's plain one sometimes does not
    // (and where the first climb was FF's already, it is not tried again);
    // then best-first search.
    void climb_then_search(const TemporalState& init, const Evaluation& e, bool timed) {
        if (hill_climb(init, e, {}) || stop_ != Stop::None) return;
        heuristic_.set_time_aware(false);
        const Evaluation plain = timed ? evaluate(init) : e;
        if (!(timed && hill_climb(init, plain, {})) && stop_ == Stop::None) {
            result_.stats.used_best_first = true;
            best_first(init, plain);
        }
        heuristic_.set_time_aware(timed);
    }

    // Without time, LAMA's way: deferred best-first search and no
    // hill-climbing. FF's two lists alone first, for a quarter plateau
    // (see plateau_limit); then, from the start again, with the landmark
    // count and the type buckets as well. Exploring leads FF's lists into
    // the dead ends the relaxation cannot see: in child-snack, a gluten-free
    // sandwich made for a child who did not need one leaves an allergic one
    // hungry, and FF's lists alone solve it in 6,000 states where all four
    // lists searched 300,000. Measured on the corpus at 10 s, climbing first
    // solved barman 2014 p02 (3 pairs, 5.6 s) and satellite numeric p01, and
    // left floor-tile (7 pairs) and parking 2014 (6) too little time.
    void deferred_search(const TemporalState& init, const Evaluation& e, bool timed) {
        heuristic_.set_time_aware(false);
        const Evaluation plain = timed ? evaluate(init) : e;
        result_.stats.used_best_first = true;
        const heuristic::LandmarkGraph landmarks(task_);
        const heuristic::LandmarkCount landmark_count(landmarks);
        const size_t ff_alone = result_.stats.evaluated + plateau_limit() / 4;
        if (!lazy_best_first(init, plain, landmark_count, false, ff_alone) && stop_ == Stop::None)
            lazy_best_first(init, plain, landmark_count, true, SIZE_MAX);
        heuristic_.set_time_aware(timed);
    }

    SearchResult finish(SearchOutcome outcome) {
        result_.outcome = outcome;
        return std::move(result_);
    }

    bool out_of_budget() {
        if (stop_ != Stop::None) return true;
        if ((++checks_ & 63) != 0) return false;
        if (limits_.cancel && limits_.cancel->load(std::memory_order_relaxed))
            stop_ = Stop::Cancel;
        else if (Clock::now() >= limits_.deadline)
            stop_ = Stop::Timeout;
        else if (stored_bytes_ > limits_.memory_limit_bytes)
            stop_ = Stop::Memory;
        return stop_ != Stop::None;
    }

    Evaluation evaluate(const TemporalState& s) {
        ++result_.stats.evaluated;
        Evaluation e = heuristic_.evaluate(s);
        if (e.value == kDeadEnd) ++result_.stats.dead_ends;
        return e;
    }

    size_t state_bytes(const TemporalState& s) const {
        // Facts, values, running actions, and the happening this state added.
        return sizeof(Node) + s.facts.words().size() * 8 + s.values.size() * 8 +
               s.running.size() * sizeof(RunningAction) + 256;
    }

    double quality(const TemporalState& s) const {
        if (!task_.has_metric) return s.makespan;
        std::vector<double> values = s.values;
        if (task_.total_time_var >= 0) values[task_.total_time_var] = s.makespan;
        const double m = task_.metric.expression.eval(values);
        return task_.metric.minimize ? m : -m;
    }

    // Records the plan of goal state `s` if it beats the best so far.
    bool record(const TemporalState& s) {
        const double q = quality(s);
        if (!result_.plans.empty() && q >= best_quality_ - 1e-9) return false;
        FoundPlan plan;
        plan.actions = applier_.schedule(s);
        plan.makespan = s.makespan;
        plan.metric = task_.metric.minimize || !task_.has_metric ? q : -q;
        plan.seconds = std::chrono::duration<double>(Clock::now() - started_).count();
        if (!accept_(plan)) return false;
        best_quality_ = q;
        best_makespan_ = s.makespan;
        result_.plans.push_back(std::move(plan));
        return true;
    }

    // Helpful snaps and the ends of running actions: the least destructive
    // first, and among those, starts before ends (what starts while others
    // run makes a shorter plan); a seeded order among equals.
    std::vector<Snap> preferred(const TemporalState& s, const Evaluation& e, bool eager_starts) {
        std::vector<std::pair<Snap, int>> options;  // snap, conflicts
        for (size_t i = 0; i < e.helpful.size(); ++i) options.emplace_back(e.helpful[i], e.conflicts[i]);
        for (const auto& r : s.running) options.emplace_back(Snap{SnapKind::End, r.action}, 0);
        auto key = [](const auto& o) {
            return std::tuple(static_cast<int>(o.first.kind), o.first.index, o.second);
        };
        std::sort(options.begin(), options.end(),
                  [&](const auto& a, const auto& b) { return key(a) < key(b); });
        options.erase(std::unique(options.begin(), options.end(),
                                  [](const auto& a, const auto& b) { return a.first == b.first; }),
                      options.end());
        std::shuffle(options.begin(), options.end(), random_);
        std::vector<std::pair<int, Snap>> ranked;
        int destructive_starts = 0;
        for (const auto& [snap, conflicts] : options)
            ranked.emplace_back(rank(snap, conflicts, eager_starts, destructive_starts), snap);
        std::stable_sort(ranked.begin(), ranked.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        std::vector<Snap> out;
        for (const auto& [rank, snap] : ranked) out.push_back(snap);
        return out;
    }

    // Eager (see improve): starts that destroy nothing the relaxed plan
    // needs, then kEagerDestructiveStarts that do, then ends, then the other
    // destructive starts. Not all of them before the ends: when one agent is
    // wanted everywhere at once, every start that moves it looks alike, and
    // trying them all first makes each step a plateau.
    static int rank(const Snap& snap, int conflicts, bool eager_starts, int& destructive_starts) {
        const int ending = snap.kind == SnapKind::End;
        if (!eager_starts) return 2 * conflicts + ending;
        if (ending) return 2;
        if (conflicts == 0) return 0;
        return destructive_starts++ < kEagerDestructiveStarts ? 1 : 3;
    }

    // Enforced hill-climbing: breadth-first over helpful successors until a
    // state with a better heuristic value turns up; commit to it and repeat.
    bool hill_climb(const TemporalState& init, const Evaluation& init_eval, const ClimbOptions& options) {
        TemporalState current = init;
        Evaluation current_eval = init_eval;
        while (!applier_.is_goal(current)) {
            auto next = improve_from(current, current_eval, options);
            if (!next) return false;
            current = std::move(next->first);
            current_eval = std::move(next->second);
        }
        return record(current);
    }

    std::optional<std::pair<TemporalState, Evaluation>> improve_from(const TemporalState& from,
                                                                     const Evaluation& from_eval,
                                                                     const ClimbOptions& options) {
        const int h = from_eval.value;
        std::deque<std::pair<TemporalState, std::vector<Snap>>> queue;
        std::unordered_set<size_t> seen{from.situation_hash(variables_read_)};
        queue.emplace_back(from, preferred(from, from_eval, options.eager_starts));
        // A plateau this wide is better left to best-first search.
        const size_t give_up = std::min(result_.stats.evaluated + plateau_limit(), options.evaluation_cap);
        // Steepest: of the improving children of `from`, the best value, then
        // the earliest finish, rather than the first found.
        std::optional<std::pair<TemporalState, Evaluation>> best;
        auto better = [](const Evaluation& e, const auto& than) {
            return !than || std::pair(e.value, e.finish) < std::pair(than->second.value, than->second.finish);
        };
        for (bool first_level = true; !queue.empty() && result_.stats.evaluated < give_up;
             first_level = false) {
            auto [state, snaps] = std::move(queue.front());
            queue.pop_front();
            ++result_.stats.expanded;
            for (const Snap& snap : snaps) {
                if (out_of_budget()) return std::nullopt;
                auto next = applier_.apply(state, snap);
                if (!next || next->makespan >= options.bound ||
                    !seen.insert(next->situation_hash(variables_read_)).second)
                    continue;
                ++result_.stats.generated;
                Evaluation e = evaluate(*next);
                if (e.value == kDeadEnd || e.finish >= options.bound) continue;
                const bool improving = e.value < h || applier_.is_goal(*next);
                if (improving && options.steepest && first_level) {
                    if (better(e, best)) best.emplace(std::move(*next), std::move(e));
                    continue;
                }
                if (improving) return std::pair(std::move(*next), std::move(e));
                auto more = preferred(*next, e, options.eager_starts);
                queue.emplace_back(std::move(*next), std::move(more));
            }
            if (best) return best;
        }
        return std::nullopt;
    }

    // Greedy best-first search with two open lists (all successors, and those
    // reached by helpful snaps), taken in turn as Fast Downward alternates
    // its open lists; duplicates are detected on the situation, keeping the one with
    // the earlier makespan. With `bound`, states that cannot beat it are cut; it
    // gives up once the search has evaluated `evaluation_cap` states.
    void best_first(const TemporalState& init, const Evaluation& init_eval,
                    double bound = grounding::kInfinity, size_t evaluation_cap = SIZE_MAX) {
        using Entry = std::tuple<int, double, size_t>;  // h, makespan, node
        const bool improving = bound < grounding::kInfinity;
        std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_all, open_helpful;
        SearchSpace space;
        auto& nodes = space.nodes;
        auto& by_situation = space.by_situation;
        Release release{space, stop_};
        nodes.push_back({init, init_eval.helpful});
        open_all.emplace(init_eval.value, 0.0, 0);
        by_situation[init.situation_hash(counted(improving))].push_back(0);
        stored_bytes_ = state_bytes(init);
        for (size_t turn = 0; !open_all.empty() || !open_helpful.empty(); ++turn) {
            if (out_of_budget() || result_.stats.evaluated >= evaluation_cap) return;
            auto& open = (turn % 2 && !open_helpful.empty()) || open_all.empty() ? open_helpful : open_all;
            const size_t id = std::get<2>(open.top());
            open.pop();
            const TemporalState state = nodes[id].state;
            if (state.makespan >= bound) continue;
            ++result_.stats.expanded;
            std::vector<Snap> helpful = std::move(nodes[id].helpful);
            for (const auto& r : state.running) helpful.push_back({SnapKind::End, r.action});
            for (const Snap& snap : applier_.applicable(state)) {
                if (out_of_budget()) return;
                auto next = applier_.apply(state, snap);
                if (!next || next->makespan >= bound) continue;
                ++result_.stats.generated;
                if (applier_.is_goal(*next)) {
                    if (record(*next) && bound == grounding::kInfinity) return;
                    if (!result_.plans.empty()) bound = std::min(bound, best_makespan_bound());
                    continue;
                }
                if (is_duplicate(*next, nodes, by_situation, improving)) continue;
                Evaluation ne = evaluate(*next);
                if (ne.value == kDeadEnd || ne.finish >= bound) continue;
                const size_t nid = nodes.size();
                stored_bytes_ += state_bytes(*next);
                by_situation[next->situation_hash(counted(improving))].push_back(nid);
                const bool is_helpful = std::find(helpful.begin(), helpful.end(), snap) != helpful.end();
                open_all.emplace(ne.value, next->makespan, nid);
                if (is_helpful) open_helpful.emplace(ne.value, next->makespan, nid);
                nodes.push_back({std::move(*next), std::move(ne.helpful)});
            }
        }
    }

    // Greedy best-first search with deferred evaluation, as LAMA searches
    // classical tasks: a successor waits in the open lists at its parent's
    // values and is generated and evaluated only when taken out. Where a
    // state has hundreds of applicable actions and one evaluation walks tens
    // of thousands, this evaluates a few states per step instead of all of
    // them. Makespan means nothing to order by here: the task has no
    // durations.
    //
    // FF's lists: all successors by FF's value, and the helpful ones. With
    // `explore`, two more: all successors by the landmark count (ties by
    // FF's value), which breaks FF's plateaus where goals are many and alike
    // (in visit-all a step away from the start leaves FF's value as it
    // was), and the type buckets. Turns rotate over the lists; while boosted
    // after FF's value or the count improves, FF's turns go to the helpful
    // list (Fast Downward's boost). LAMA's list of landmark achievers lost
    // maintenance on the corpus (6 pairs, measured when climbs came first),
    // its achievers there leading to dead ends; it is not among them.
    //
    // Returns whether it found a plan; it gives up once the search has
    // evaluated `evaluation_cap` states.
    bool lazy_best_first(const TemporalState& init, const Evaluation& init_eval,
                         const heuristic::LandmarkCount& landmark_count, bool explore,
                         size_t evaluation_cap) {
        // Parent's value, a second value for ties, order, parent node, snap.
        using Entry = std::tuple<int, int, size_t, size_t, Snap>;
        auto later = [](const Entry& a, const Entry& b) {
            return std::tuple(std::get<0>(a), std::get<1>(a), std::get<2>(a)) >
                   std::tuple(std::get<0>(b), std::get<1>(b), std::get<2>(b));
        };
        using Open = std::priority_queue<Entry, std::vector<Entry>, decltype(later)>;
        enum List : size_t { kAll, kHelpful, kLandmarks };
        std::array<Open, 3> open{Open(later), Open(later), Open(later)};
        // The count sees facts only: where conditions read fluents (fuel,
        // capacity), states that differ in them alone look alike to it, and
        // its list wandered among them (numeric satellite: 1.4 million
        // states, where FF's lists alone solve it in 4,800). Its progress
        // still boosts the helpful list there: a landmark reached is
        // progress whatever the fluents say.
        const bool count_landmarks = explore && !reads_fluents();
        std::vector<heuristic::ReachedLandmarks> reached{landmark_count.initial(init)};
        SearchSpace space;
        Release release{space, stop_};
        auto& nodes = space.nodes;
        auto& by_situation = space.by_situation;
        std::vector<int> depth{0};
        TypeBuckets types;
        size_t order = 0;
        int best_ff = init_eval.value, best_landmarks = landmark_count.value(reached[0], init), boost = 0;
        auto expand = [&](size_t id, int ff, int landmark_value) {
            ++result_.stats.expanded;
            std::vector<Snap> helpful = std::move(nodes[id].helpful);
            for (const Snap& snap : applier_.applicable(nodes[id].state)) {
                ++result_.stats.generated;
                open[kAll].emplace(ff, 0, order, id, snap);
                stored_bytes_ += sizeof(Entry);
                if (count_landmarks) {
                    open[kLandmarks].emplace(landmark_value, ff, order, id, snap);
                    stored_bytes_ += sizeof(Entry);
                }
                if (explore) {
                    types.push({ff, depth[id]}, {id, snap});
                    stored_bytes_ += sizeof(TypeBuckets::Entry);
                }
                if (std::find(helpful.begin(), helpful.end(), snap) != helpful.end()) {
                    open[kHelpful].emplace(ff, 0, order, id, snap);
                    stored_bytes_ += sizeof(Entry);
                }
                ++order;
            }
        };
        const size_t lists = count_landmarks ? 3 : 2;
        const size_t turns = lists + (explore ? 1 : 0);  // the last turn is the buckets'
        // The next parent and snap, or none when every list is empty.
        auto take = [&](size_t turn) -> std::optional<TypeBuckets::Entry> {
            const size_t t = turn % turns;
            if (t == lists && !types.empty()) return types.pop(random_);
            Open* list = nullptr;
            if (boost > 0 && (t == kAll || t == kHelpful) && !open[kHelpful].empty()) list = &open[kHelpful];
            for (size_t i = 0; !list && i < lists; ++i)
                if (auto& l = open[(t + i) % lists]; !l.empty()) list = &l;
            if (!list) return types.empty() ? std::nullopt : std::optional(types.pop(random_));
            const auto [value, tie, entry_order, parent, snap] = list->top();
            list->pop();
            return TypeBuckets::Entry{parent, snap};
        };
        nodes.push_back({init, init_eval.helpful});
        by_situation[init.situation_hash(variables_read_)].push_back(0);
        stored_bytes_ = state_bytes(init);
        expand(0, init_eval.value, best_landmarks);
        for (size_t turn = 0;; ++turn) {
            if (out_of_budget() || result_.stats.evaluated >= evaluation_cap) return false;
            const auto entry = take(turn);
            if (!entry) return false;
            const auto [parent, snap] = *entry;
            boost = std::max(0, boost - 1);
            auto next = applier_.apply(nodes[parent].state, snap);
            if (!next) continue;
            if (applier_.is_goal(*next)) {
                if (record(*next)) return true;
                continue;
            }
            if (is_duplicate(*next, nodes, by_situation, false)) continue;
            Evaluation e = evaluate(*next);
            if (e.value == kDeadEnd) continue;
            heuristic::ReachedLandmarks now_reached = landmark_count.after(reached[parent], *next);
            const int landmark_value = landmark_count.value(now_reached, *next);
            if (e.value < best_ff || landmark_value < best_landmarks) boost += kBoost;
            best_ff = std::min(best_ff, e.value);
            best_landmarks = std::min(best_landmarks, landmark_value);
            const size_t id = nodes.size();
            stored_bytes_ += state_bytes(*next) + now_reached.words().size() * 8 + sizeof(int);
            by_situation[next->situation_hash(variables_read_)].push_back(id);
            nodes.push_back({std::move(*next), std::move(e.helpful)});
            reached.push_back(std::move(now_reached));
            depth.push_back(depth[parent] + 1);
            expand(id, e.value, landmark_value);
        }
    }

    // A state seen before is searched again only when improving plans and
    // when it is reached earlier than before.
    bool is_duplicate(const TemporalState& s, const std::vector<Node>& nodes,
                      const std::unordered_map<size_t, std::vector<size_t>>& by_situation,
                      bool improving) const {
        const std::vector<char>& compared = counted(improving);
        auto it = by_situation.find(s.situation_hash(compared));
        if (it == by_situation.end()) return false;
        return std::any_of(it->second.begin(), it->second.end(), [&](size_t id) {
            return nodes[id].state.same_situation(s, compared) &&
                   (!improving || nodes[id].state.makespan <= s.makespan + 1e-9);
        });
    }

    // The variables duplicate detection compares. A search for any plan
    // needs only those that decide what can follow; one that improves a
    // metric all of them, or a state reached at less cost would be dropped.
    const std::vector<char>& counted(bool improving) const {
        return improving ? all_variables_ : variables_read_;
    }

    // Plans must end earlier than the best so far, unless the metric is not
    // about time, in which case makespan cannot be used to cut.
    double best_makespan_bound() const {
        return time_metric() ? best_makespan_ - 1e-6 : grounding::kInfinity;
    }

    // Evaluations a climb spends on one plateau. In a task without time
    // (whose climbs only improve a plan), the climb gives up after about
    // kPlateauWork graph elements walked: 28,000 evaluations of a
    // 5,000-element visit-all grid, where it had spent 50,000 (6 s of a
    // 10 s limit) on the first plateau. A quarter of it is what FF's lists
    // get alone there (see deferred_search).
    size_t plateau_limit() const {
        if (has_time()) return kPlateauLimit;
        const size_t elements = task_.actions.size() + task_.facts.size();
        return std::min(kPlateauLimit, std::max<size_t>(1, kPlateauWork / std::max<size_t>(1, elements)));
    }

    // Whether any condition reads a fluent, in a task without time (the one
    // that asks). Grounding folds numeric conditions of constants away, so
    // one that is left reads a fluent, and variables_read_ has it; a duration
    // that reads one, which would count too, needs a durative action.
    bool reads_fluents() const {
        return std::any_of(variables_read_.begin(), variables_read_.end(),
                           [](char read) { return read != 0; });
    }

    bool time_metric() const { return !task_.has_metric || task_.metric.uses_total_time; }

    bool has_time() const {
        return !task_.timed_literals.empty() || std::any_of(task_.actions.begin(), task_.actions.end(),
                                                            [](const auto& a) { return a.durative; });
    }

    // Half the budget goes to hill-climbing again from the start, each climb
    // in another seeded order and cut where it cannot beat the best plan,
    // every other one starting whatever helps before ending anything (which
    // packs actions side by side), and the last two of every four steepest
    // (the best child, earliest makespan first); the rest to best-first search
    // below the best makespan so far.
    void improve(const TemporalState& init, const Evaluation& init_eval) {
        const size_t spent = result_.stats.evaluated;
        const size_t cap =
            spent + static_cast<size_t>(limits_.improvement_effort * static_cast<double>(spent)) + 300;
        const size_t climbs_until = spent + (cap - spent) / 2;
        for (int climb = 0;
             climb < kMaxClimbs && stop_ == Stop::None && result_.stats.evaluated < climbs_until; ++climb) {
            hill_climb(init, init_eval,
                       {.eager_starts = climb % 2 == 0,
                        .steepest = climb % 4 >= 2,
                        .bound = best_makespan_bound(),
                        .evaluation_cap = cap});
        }
        if (stop_ == Stop::None) best_first(init, init_eval, best_makespan_bound(), cap);
    }

    const grounding::Task& task_;
    const SearchLimits& limits_;
    const std::function<bool(const FoundPlan&)>& accept_;
    SnapApplier applier_;
    heuristic::RelaxedPlanHeuristic heuristic_;
    // Duplicate detection without total-cost: in IPC's action-cost domains
    // every path to a state had its own cost, so no state was ever a
    // duplicate and a truck driving back and forth made new states forever.
    const std::vector<char> variables_read_, all_variables_;
    std::mt19937_64 random_;
    Clock::time_point started_;
    SearchResult result_;
    Stop stop_ = Stop::None;
    uint64_t checks_ = 0;
    size_t stored_bytes_ = 0;
    double best_quality_ = 0.0, best_makespan_ = 0.0;
};

}  // namespace

SearchResult find_plan(const grounding::Task& task, const SearchLimits& limits,
                       const std::function<bool(const FoundPlan&)>& accept) {
    return Search(task, limits, accept).run();
}

}  // namespace plansim::search
