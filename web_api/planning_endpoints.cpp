#include "web_api/planning_endpoints.hpp"

#include "planning/pddl/error.hpp"
#include "planning/pddl/model.hpp"
#include "planning/plan/plan.hpp"
#include "planning/planner/planner.hpp"
#include "planning/validation/validator.hpp"
#include "server/mission/planner_json.hpp"
#include "web_api/error.hpp"
#include "web_api/request_json.hpp"

namespace plansim::web_api {
namespace {

ApiError pddl_error(const std::string& item, const pddl::PddlError& e) {
    return ApiError(422, "pddl_error",
                    item + ":" + std::to_string(e.where().line) + ":" + std::to_string(e.where().column) +
                        ": " + e.message(),
                    {{"item", item}, {"line", e.where().line}, {"column", e.where().column}});
}

pddl::Model read_model(sim::ObjectReader& fields, const PlanningLimits& limits) {
    std::string domain_text = bounded_string(fields, "domain", limits.max_pddl_bytes);
    std::string problem_text = bounded_string(fields, "problem", limits.max_pddl_bytes);
    pddl::Model m;
    try {
        m = pddl::load_model(domain_text, "domain", problem_text, "problem");
    } catch (const pddl::ModelError& e) {
        throw pddl_error(e.part_name(), e);
    }
    std::size_t objects = m.problem.objects.size() + m.domain.constants.size();
    if (objects > limits.max_objects)
        throw ApiError(422, "too_many_objects",
                       "problem: " + std::to_string(objects) + " objects, over the limit of " +
                           std::to_string(limits.max_objects),
                       {{"item", "problem"}, {"limit", limits.max_objects}});
    return m;
}

nlohmann::json step_json(const plan::PlanStep& step) {
    nlohmann::json j = {{"time", step.time}, {"action", plan::to_text(step.action)}};
    j["duration"] = step.duration ? nlohmann::json(*step.duration) : nlohmann::json(nullptr);
    return j;
}

}  // namespace

nlohmann::json plan_endpoint(const nlohmann::json& body, const PlanningLimits& limits,
                             const std::atomic<bool>* cancel) {
    sim::ObjectReader fields(body, "");
    pddl::Model m = read_model(fields, limits);
    planner::PlannerOptions options;
    options.time_limit_s = fields.number("time_limit_s", 0.001, limits.max_time_limit_s)
                               .value_or(std::min(10.0, limits.max_time_limit_s));
    options.seed = static_cast<std::uint64_t>(
        fields.integer("seed", 0, std::numeric_limits<std::int64_t>::max()).value_or(1));
    options.anytime = fields.boolean("anytime").value_or(true);
    fields.finish();
    options.cancel = cancel;

    planner::PlanResult r = planner::solve(m.domain, m.problem, options);
    nlohmann::json out = {{"status", planner::to_string(r.status)},
                          {"solved", planner::is_solved(r.status)},
                          {"message", r.message},
                          {"stats", mission::to_json(r.stats)}};
    out["plan"] = r.plan ? nlohmann::json(plan::to_text(*r.plan)) : nlohmann::json(nullptr);
    out["steps"] = nlohmann::json::array();
    if (r.plan)
        for (const auto& step : r.plan->steps) out["steps"].push_back(step_json(step));
    out["makespan"] = r.plan ? nlohmann::json(r.makespan) : nlohmann::json(nullptr);
    out["metric"] = r.metric ? nlohmann::json(*r.metric) : nlohmann::json(nullptr);
    return out;
}

nlohmann::json validate_endpoint(const nlohmann::json& body, const PlanningLimits& limits) {
    sim::ObjectReader fields(body, "");
    pddl::Model m = read_model(fields, limits);
    std::string plan_text = bounded_string(fields, "plan", limits.max_pddl_bytes);
    fields.finish();
    plan::Plan plan;
    try {
        plan = plan::parse_plan(plan_text, "plan", {.planner_output = true});
        // A planner's output may carry progress lines round its plan, but text
        // with no step at all is no plan: the strict reader names its first
        // line that is neither a step nor a comment (422).
        if (plan.steps.empty()) plan = plan::parse_plan(plan_text, "plan");
    } catch (const pddl::PddlError& e) {
        throw pddl_error("plan", e);
    }
    validation::ValidationResult r = validation::validate(m.domain, m.problem, plan);
    auto or_null = [](const auto& opt) { return opt ? nlohmann::json(*opt) : nlohmann::json(nullptr); };
    return {{"valid", r.valid},   {"makespan", r.makespan},  {"metric", or_null(r.metric)},
            {"reason", r.reason}, {"step", or_null(r.step)}, {"time", or_null(r.time)},
            {"action", r.action}, {"condition", r.condition}};
}

}  // namespace plansim::web_api
