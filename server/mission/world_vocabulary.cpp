#include "server/mission/world_vocabulary.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "server/mission/physical_controllers.hpp"

namespace plansim::mission {
namespace {

std::optional<int> trailing_number(const std::vector<std::string>& words) {
    if (words.size() < 2 || !std::isdigit(static_cast<unsigned char>(words.back()[0]))) return std::nullopt;
    return std::stoi(words.back());
}

// The end-of-action add effects of `action` over its parameters.
void end_adds(const pddl::Effect& e, bool at_end, std::vector<pddl::Atom>& out) {
    switch (e.kind) {
        case pddl::Effect::Kind::And:
            for (const auto& c : e.children) end_adds(c, at_end, out);
            break;
        case pddl::Effect::Kind::Timed:
            if (e.time == pddl::TimeSpec::AtEnd)
                for (const auto& c : e.children) end_adds(c, true, out);
            break;
        case pddl::Effect::Kind::Add:
            if (at_end) out.push_back(e.atom);
            break;
        default: break;  // conditional and quantified effects are no goal a sentence names
    }
}

struct Operator {
    std::string name;
    std::vector<pddl::TypedName> parameters;
    std::vector<pddl::Atom> adds;
};

std::optional<Operator> find_operator(const pddl::Domain& domain, const std::string& name) {
    Operator op{name, {}, {}};
    if (const pddl::DurativeAction* a = domain.find_durative_action(name)) {
        op.parameters = a->parameters;
        end_adds(a->effect, false, op.adds);
    } else if (const pddl::Action* b = domain.find_action(name)) {
        op.parameters = b->parameters;
        end_adds(b->effect, true, op.adds);
    } else {
        return std::nullopt;
    }
    return op;
}

// The one object of the problem that fits `parameter` (the robot), if one.
std::optional<std::string> only_object(const pddl::Domain& domain, const pddl::Problem& problem,
                                       const pddl::TypedName& parameter) {
    std::optional<std::string> found;
    for (const pddl::TypedName& o : problem.objects)
        if (domain.fits(o.types, parameter.types)) {
            if (found) return std::nullopt;
            found = o.name;
        }
    return found;
}

// The add effect of `op` over the waypoint parameter and `extra` other
// parameters (each filled by the one object of its type).
std::optional<GoalShape> shape_of(const pddl::Domain& domain, const pddl::Problem& problem,
                                  const Operator& op, const std::string& waypoint_parameter,
                                  std::size_t extra) {
    for (const pddl::Atom& atom : op.adds) {
        if (atom.args.size() != extra + 1) continue;
        GoalShape shape{atom.name, {}, 0, op.name};
        bool fits = true, has_place = false;
        for (std::size_t i = 0; i < atom.args.size() && fits; ++i) {
            const std::string& arg = atom.args[i].name;
            if (arg == waypoint_parameter) {
                shape.place_arg = i;
                shape.args.push_back("?");
                has_place = true;
                continue;
            }
            auto p = std::find_if(op.parameters.begin(), op.parameters.end(),
                                  [&](const pddl::TypedName& t) { return t.name == arg; });
            std::optional<std::string> object =
                p == op.parameters.end() ? std::nullopt : only_object(domain, problem, *p);
            fits = object.has_value();
            if (object) shape.args.push_back(*object);
        }
        if (fits && has_place) return shape;
    }
    return std::nullopt;
}

std::string waypoint_parameter_of(const Operator& op, const std::string& configured) {
    if (!configured.empty()) return configured;
    return op.parameters.empty() ? "" : op.parameters.back().name;
}

void read_shapes(const WorldModel& world, const pddl::Domain& domain, const pddl::Problem& problem,
                 CommandVocabulary& out) {
    for (const auto& [name, config] : world.controllers) {
        std::optional<Operator> op = find_operator(domain, name);
        if (!op) continue;
        if (config.type == "speak") {
            const SpeakOptions speak = parse_speak_options(config.options, "controllers." + name);
            out.default_minutes = speak.minutes;
            if (auto s =
                    shape_of(domain, problem, *op, waypoint_parameter_of(*op, speak.waypoint_parameter), 0))
                out.shapes.emplace(Verb::notify, *s);
        } else if (config.type == "navigate") {
            const NavigateOptions nav = parse_navigate_options(config.options, "controllers." + name);
            if (auto s = shape_of(domain, problem, *op, nav.to_parameter, 0))
                out.shapes.emplace(Verb::visit, *s);
            if (auto s = shape_of(domain, problem, *op, nav.to_parameter, 1))
                out.shapes.emplace(Verb::go, *s);
        }
    }
}

Place& place_for(CommandVocabulary& v, const std::string& waypoint, const pddl::Problem& problem) {
    for (Place& p : v.places)
        if (p.waypoint == waypoint) return p;
    Place p;
    p.waypoint = waypoint;
    p.label = waypoint;
    p.in_problem = problem.find_object(waypoint) != nullptr;
    p.names.push_back(name_words(waypoint));
    v.places.push_back(p);
    return v.places.back();
}

void add_name(Place& p, const std::string& text) {
    std::vector<std::string> words = name_words(text);
    if (words.empty() || std::find(p.names.begin(), p.names.end(), words) != p.names.end()) return;
    if (auto n = trailing_number(words); n && std::find(words.begin(), words.end(), "room") != words.end())
        p.room_number = p.room_number.value_or(*n);
    p.names.push_back(std::move(words));
}

}  // namespace

CommandVocabulary make_vocabulary(const WorldModel& world, const pddl::Domain& domain,
                                  const pddl::Problem& problem) {
    if (problem.objects.empty()) throw std::invalid_argument("the problem has no objects to name");
    CommandVocabulary out;
    out.world = world.name;
    for (const Waypoint& w : world.waypoints) {
        Place& p = place_for(out, w.name, problem);
        if (!w.label.empty()) {
            p.label = w.label;
            add_name(p, w.label);
        }
    }
    for (const Room& r : world.rooms) {
        if (r.waypoint.empty()) continue;
        Place& p = place_for(out, r.waypoint, problem);
        p.is_room = true;
        add_name(p, r.name);
        if (!r.label.empty()) add_name(p, r.label);
    }
    read_shapes(world, domain, problem, out);
    return out;
}

}  // namespace plansim::mission
