#include "io/json_writer.h"

#include "lang/printer.h"

namespace chop::io {

namespace {

using json = nlohmann::ordered_json;

json node_json(const PlanReport& r, const search::Plan& p, const std::vector<std::vector<uint32_t>>& below,
               const std::vector<uint32_t>& parent, uint32_t id) {
  const search::TreeNode& n = p.tree.nodes[id];
  json j;
  j["id"] = id;
  j["task"] = detail::task_text(r, p, n);
  j["primitive"] = n.primitive;
  if (n.primitive) {
    if (n.step < p.steps.size()) j["step"] = n.step + 1;
    else j["step"] = nullptr;
  } else {
    j["method"] = detail::method_name(r, n);
    j["method_index"] = n.method;
    std::string label = detail::branch_label(r, n);
    j["branch"] = label.empty() ? json(nullptr) : json(label);
    j["branch_index"] = n.branch;
  }
  j["parent"] = parent[id] == UINT32_MAX ? json(nullptr) : json(parent[id]);
  j["children"] = n.children;
  j["steps"] = below[id];
  return j;
}

json step_json(const PlanReport& r, const search::PlanStep& s, std::size_t number) {
  const lang::TermStore& ts = *r.model.terms;
  json j;
  j["number"] = number;
  j["action"] = lang::term_text(ts, s.action);
  std::vector<lang::TermId> parts = ts.kind(s.action) == lang::TermKind::CONS ? ts.elements(s.action) : std::vector<lang::TermId>{s.action};
  j["name"] = parts.empty() ? std::string() : lang::term_text(ts, parts.front());
  json args = json::array();
  for (std::size_t i = 1; i < parts.size(); ++i) args.push_back(lang::term_text(ts, parts[i]));
  j["arguments"] = std::move(args);
  j["cost"] = s.cost;
  return j;
}

json schedule_json(const PlanReport& r, const priority::Schedule& s) {
  json j;
  j["plan"] = 1;
  j["order"] = s.order;
  json tasks = json::array();
  for (const auto& t : s.tasks) {
    json steps = json::array();
    for (uint32_t i = 0; i < t.step_count; ++i) steps.push_back(t.first_step + i + 1);
    tasks.push_back({{"request_index", t.request_index},
                     {"task", lang::term_text(*r.model.terms, t.task)},
                     {"category", t.category.empty() ? json(nullptr) : json(t.category)},
                     {"rank", t.rank},
                     {"duration", t.duration},
                     {"start", t.start},
                     {"finish", t.finish},
                     {"waiting", t.waiting},
                     {"steps", std::move(steps)}});
  }
  j["tasks"] = std::move(tasks);
  json totals = json::array();
  for (const auto& t : s.totals)
    totals.push_back({{"category", t.category}, {"rank", t.rank}, {"tasks", t.tasks}, {"waiting", t.waiting}});
  j["totals"] = std::move(totals);
  j["total_waiting"] = s.total_waiting;
  j["makespan"] = s.makespan;
  return j;
}

}  // namespace

nlohmann::ordered_json plan_object_json(const lang::Model& model, const search::Plan& p, std::size_t number) {
  static const search::SearchResult no_result;
  const PlanReport r{model, no_result, "", nullptr};  // names tasks and methods from the model
  json pj;
  pj["number"] = number;
  pj["part"] = p.part;
  pj["cost"] = p.cost;
  pj["counts"] = {{"actions", p.steps.size()}, {"tasks", detail::task_count(p)}, {"nodes", p.tree.nodes.size()}};
  json steps = json::array();
  for (std::size_t i = 0; i < p.steps.size(); ++i) steps.push_back(step_json(r, p.steps[i], i + 1));
  pj["steps"] = std::move(steps);
  auto below = detail::steps_below(p);
  std::vector<uint32_t> parent(p.tree.nodes.size(), UINT32_MAX);
  for (uint32_t i = 0; i < p.tree.nodes.size(); ++i)
    for (uint32_t c : p.tree.nodes[i].children) parent[c] = i;
  json nodes = json::array();
  for (uint32_t i = 0; i < p.tree.nodes.size(); ++i) nodes.push_back(node_json(r, p, below, parent, i));
  pj["tree"] = {{"roots", p.tree.roots}, {"nodes", std::move(nodes)}};
  return pj;
}

nlohmann::ordered_json plan_json(const PlanReport& r) {
  json doc;
  doc["format"] = "chop-plan";
  doc["version"] = kJsonFormatVersion;
  doc["domain"] = r.model.domain.name;
  doc["problem"] = r.problem;
  doc["status"] = detail::status_name(r.result.status);
  json plans = json::array();
  for (std::size_t k = 0; k < r.result.plans.size(); ++k) plans.push_back(plan_object_json(r.model, r.result.plans[k], k + 1));
  doc["plans"] = std::move(plans);
  doc["schedule"] = r.schedule ? schedule_json(r, *r.schedule) : json(nullptr);
  const auto& s = r.result.stats;
  doc["statistics"] = {{"nodes", s.nodes},
                       {"backtracks", s.backtracks},
                       {"satisfier_checks", s.satisfier_checks},
                       {"max_depth", s.max_depth},
                       {"seconds", s.seconds}};
  return doc;
}

std::string json_text(const PlanReport& r) { return plan_json(r).dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n"; }

}  // namespace chop::io
