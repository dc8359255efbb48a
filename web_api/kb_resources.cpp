#include "web_api/kb_resources.hpp"

#include "planning/pddl/printer.hpp"
#include "web_api/error.hpp"
#include "web_api/request_json.hpp"

namespace plansim::web_api {
namespace {

using nlohmann::json;

template <class F>
auto guarded(F&& f) {
    try {
        return f();
    } catch (const knowledge::KnowledgeError& e) {
        throw ApiError(422, std::string(knowledge::code_name(e.code())), e.what());
    }
}

json typed_names(const std::vector<pddl::TypedName>& list) {
    json out = json::array();
    for (const auto& t : list) {
        std::string type = t.types.size() == 1 ? t.types[0] : "(either";
        if (t.types.size() != 1) {
            for (const auto& ty : t.types) type += " " + ty;
            type += ")";
        }
        out.push_back({{"name", t.name}, {"type", type}});
    }
    return out;
}

template <class T>
json texts(const std::vector<T>& items) {
    json out = json::array();
    for (const auto& i : items) out.push_back(pddl::to_pddl(i));
    return out;
}

json conditions(const knowledge::ConditionSet& c) {
    return {{"positive", texts(c.positive)},
            {"negative", texts(c.negative)},
            {"comparisons", texts(c.comparisons)},
            {"other", texts(c.other)}};
}

json effects(const knowledge::EffectSet& e) {
    return {{"add", texts(e.add)},
            {"del", texts(e.del)},
            {"numeric", texts(e.numeric)},
            {"other", texts(e.other)}};
}

template <class Decl>
json declarations(const std::vector<Decl>& decls) {
    json out = json::array();
    for (const auto& d : decls) out.push_back({{"name", d.name}, {"parameters", typed_names(d.parameters)}});
    return out;
}

std::string metric_text(const pddl::Metric& m) {
    return std::string("(") + (m.minimize ? "minimize " : "maximize ") + pddl::to_pddl(m.expression) + ")";
}

}  // namespace

json kb_read(const knowledge::KnowledgeBase& kb, const std::string& resource, const std::string& filter) {
    return guarded([&]() -> json {
        if (resource == "domain")
            return {{"name", kb.domain_name()}, {"requirements", kb.domain().requirements}};
        if (resource == "types") {
            json out = json::array();
            for (const auto& t : kb.types()) out.push_back({{"name", t.name}, {"supertypes", t.supertypes}});
            return {{"types", out}};
        }
        if (resource == "predicates") return {{"predicates", declarations(kb.predicates())}};
        if (resource == "functions") return {{"functions", declarations(kb.functions())}};
        if (resource == "operators") return {{"operators", kb.operators()}};
        if (resource == "instances") {
            std::string type = filter.empty() ? "object" : filter;
            return {{"type", type}, {"instances", kb.instances(type)}};
        }
        if (resource == "propositions") {
            // Derived facts come from the domain's rules; they are marked so a
            // client knows they are read-only.
            const std::vector<pddl::Atom> facts = kb.propositions(filter);
            std::vector<pddl::Atom> derived;
            for (const auto& f : facts)
                if (kb.domain().is_derived(f.name)) derived.push_back(f);
            return {{"propositions", texts(facts)}, {"derived", texts(derived)}};
        }
        if (resource == "fluents") {
            json out = json::array();
            for (const auto& f : kb.function_values(filter))
                out.push_back({{"head", pddl::to_pddl(f.head)}, {"value", f.value}});
            return {{"fluents", out}};
        }
        if (resource == "goals") return {{"goals", texts(kb.goals())}, {"open", texts(kb.goals_open())}};
        if (resource == "metric") {
            auto m = kb.metric();
            return {{"metric", m ? json(metric_text(*m)) : json(nullptr)}};
        }
        throw ApiError::not_found("knowledge-base resource '" + resource + "'");
    });
}

json kb_operator(const knowledge::KnowledgeBase& kb, const std::string& name) {
    auto ops = kb.operators();
    if (std::find(ops.begin(), ops.end(), name) == ops.end())
        throw ApiError::not_found("operator '" + name + "'");
    return guarded([&]() -> json {
        knowledge::OperatorDetails d = kb.operator_details(name);
        return {{"name", d.name},
                {"parameters", typed_names(d.parameters)},
                {"durative", d.durative},
                {"duration", texts(d.duration)},
                {"at_start_conditions", conditions(d.at_start_conditions)},
                {"over_all_conditions", conditions(d.over_all_conditions)},
                {"at_end_conditions", conditions(d.at_end_conditions)},
                {"at_start_effects", effects(d.at_start_effects)},
                {"at_end_effects", effects(d.at_end_effects)}};
    });
}

json kb_query(const knowledge::KnowledgeBase& kb, const json& body) {
    sim::ObjectReader fields(body, "");
    const json* items = fields.find("items");
    fields.finish();
    if (!items || !items->is_array() || items->empty())
        throw ApiError::invalid_field("items", "must be a non-empty array of PDDL conditions");
    std::vector<std::string> texts_in;
    for (std::size_t i = 0; i < items->size(); ++i) {
        if (!(*items)[i].is_string())
            throw ApiError::invalid_field("items[" + std::to_string(i) + "]", "must be a string");
        texts_in.push_back((*items)[i]);
    }
    return guarded([&]() -> json {
        knowledge::QueryResult r = kb.query_state(texts_in);
        return {{"all_true", r.all_true}, {"results", r.results}, {"false_items", texts(r.false_items)}};
    });
}

json kb_update(knowledge::KnowledgeBase& kb, KbItem item, bool add, const std::string& text) {
    return guarded([&]() -> json {
        if (item == KbItem::fact)
            add ? kb.add_fact(text) : kb.remove_fact(text);
        else
            add ? kb.add_goal(text) : kb.remove_goal(text);
        std::string what = item == KbItem::fact ? "fact" : "goal";
        return {{"revision", kb.revision()}, {"update", (add ? "add " : "remove ") + what + " " + text}};
    });
}

}  // namespace plansim::web_api
