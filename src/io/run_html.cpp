#include "io/run_html.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "io/axis.h"
#include "io/plan_report.h"
#include "io/run_report.h"
#include "lang/printer.h"

namespace chop::io {

namespace {

const char* category_color(int rank) {
  switch (rank) {
    case 1: return "#d93f3f";
    case 2: return "#f08c2a";
    case 3: return "#e8c53a";
    default: return "#8c8c9c";
  }
}

std::string num(double v) { return fmt::format("{:g}", v); }

std::string label_of(const exec::SimResult& r) { return r.label.empty() ? exec::policy_name(r.policy) : r.label; }

// "priority (optimal)" -> "priority-optimal", for ids.
std::string slug(const std::string& label) {
  std::string out;
  for (char c : label) {
    if (std::isalnum(static_cast<unsigned char>(c))) out += c;
    else if (!out.empty() && out.back() != '-') out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

// One policy's timeline as inline SVG. Rows are requests in arrival order; with several
// robots, one lane per robot comes first.
std::string timeline(const lang::TermStore& ts, const exec::SimResult& run) {
  const auto& entries = run.schedule.entries;
  double end = std::max(1.0, run.schedule.totals.makespan);
  for (const auto& x : run.actions) end = std::max(end, x.finish);
  for (const auto& e : run.log) end = std::max(end, e.time);
  const double left = 260, width = 760, row = 26;
  const double lanes = static_cast<double>(run.robots.size()), lane_row = 30;
  const double top = 30 + (lanes > 0 ? lanes * lane_row + 16 : 0);
  double height = top + row * static_cast<double>(entries.size()) + 40;
  auto x_of = [&](double t) { return left + width * t / end; };
  std::string svg = fmt::format("<svg class=\"timeline\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" data-policy=\"{}\">\n",
                                left + width + 20, height, slug(label_of(run)));
  // Replans and preemptions: thin vertical marks across all rows.
  for (const auto& e : run.log) {
    if (e.kind != exec::LogKind::REPLAN && e.kind != exec::LogKind::PREEMPT) continue;
    bool preempt = e.kind == exec::LogKind::PREEMPT;
    svg += fmt::format("<line class=\"{}\" x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\" stroke-dasharray=\"{}\"><title>{} {}: {}</title></line>\n",
                       preempt ? "preempt" : "replan", x_of(e.time), x_of(e.time), top - 8, height - 34, preempt ? "#7a1fa2" : "#9aa5b1",
                       preempt ? 2 : 1, preempt ? "none" : "3,3", num(e.time), exec::log_kind_name(e.kind), detail::html_escape(e.text));
  }
  for (std::size_t k = 0; k < run.robots.size(); ++k) {
    double y = 30 + lane_row * static_cast<double>(k);
    svg += fmt::format("<text class=\"lane-name\" x=\"4\" y=\"{:.1f}\" font-size=\"13\" font-weight=\"bold\">robot {}</text>\n", y + 17,
                       detail::html_escape(run.robots[k]));
    svg += fmt::format("<rect class=\"lane\" x=\"{}\" y=\"{:.1f}\" width=\"{}\" height=\"24\" fill=\"#eef0f4\"/>\n", left, y + 2, width);
  }
  for (const auto& x : run.actions) {
    if (x.robot < 0 || x.request >= entries.size()) continue;
    const auto& r = entries[x.request];
    double y = 30 + lane_row * static_cast<double>(x.robot);
    double w = std::max(2.0, x_of(x.finish) - x_of(x.start));
    svg += fmt::format("<rect class=\"lane-action{}\" data-robot=\"{}\" data-request=\"{}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"20\" fill=\"{}\" "
                       "stroke=\"{}\"><title>{}: {} for {} {}–{}{}</title></rect>\n",
                       x.failed ? " failed" : "", detail::html_escape(run.robots[static_cast<std::size_t>(x.robot)]), x.request, x_of(x.start), y + 4, w,
                       x.failed ? "#ffffff" : category_color(r.rank), x.failed ? "#b00020" : "#ffffff",
                       detail::html_escape(run.robots[static_cast<std::size_t>(x.robot)]), detail::html_escape(lang::term_text(ts, x.action)),
                       detail::html_escape(lang::term_text(ts, r.task)), num(x.start), num(x.finish), x.failed ? " (failed)" : "");
    if (w > 18)
      svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" fill=\"#222\" pointer-events=\"none\">{}</text>\n", x_of(x.start) + 3, y + 18,
                         x.request);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& r = entries[i];
    double y = top + row * static_cast<double>(i);
    svg += fmt::format("<text x=\"4\" y=\"{:.1f}\" font-size=\"12\">{}[{}] {}</text>\n", y + 16, lanes > 0 ? std::to_string(r.request) + " " : "",
                       detail::html_escape(r.category.empty() ? "unlisted" : r.category), detail::html_escape(lang::term_text(ts, r.task)));
    // Waiting: from arrival to finish (or to the end when not done).
    double stop = r.finish >= 0 ? r.finish : end;
    svg += fmt::format("<rect class=\"waiting\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"4\" fill=\"#d5dbe1\"/>\n", x_of(r.arrival), y + 10,
                       std::max(0.0, x_of(stop) - x_of(r.arrival)));
    svg += fmt::format("<path class=\"arrival\" d=\"M{:.1f} {:.1f} l-5 -8 h10 z\" fill=\"#34495e\"><title>arrives at {}</title></path>\n", x_of(r.arrival), y + 10,
                       num(r.arrival));
    if (r.status == exec::RequestStatus::IMPOSSIBLE)
      svg += fmt::format("<text class=\"impossible\" x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" fill=\"#b00020\">impossible: {}</text>\n", x_of(r.arrival) + 8,
                         y + 16, detail::html_escape(r.reason));
  }
  for (const auto& x : run.actions) {
    if (x.request >= entries.size()) continue;
    const auto& r = entries[x.request];
    double y = top + row * static_cast<double>(x.request);
    double w = std::max(2.0, x_of(x.finish) - x_of(x.start));
    svg += fmt::format("<rect class=\"action{}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"14\" fill=\"{}\" stroke=\"{}\"><title>{} {}–{}{}</title></rect>\n",
                       x.failed ? " failed" : "", x_of(x.start), y + 5, w, x.failed ? "#ffffff" : category_color(r.rank), x.failed ? "#b00020" : "#ffffff",
                       detail::html_escape(lang::term_text(ts, x.action)), num(x.start), num(x.finish), x.failed ? " (failed)" : "");
  }
  // Time axis.
  double axis_y = height - 30;
  svg += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"#34495e\"/>\n", left, left + width, axis_y, axis_y);
  for (double t : round_ticks(end, 10))
    svg += fmt::format("<text class=\"tick\" x=\"{:.1f}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">{}</text>\n", x_of(t), axis_y + 16, num(t));
  return svg + "</svg>\n";
}

std::string table(const lang::TermStore& ts, const exec::SimResult& run) {
  bool deadlines = run.schedule.totals.deadlines > 0;
  bool fleet = !run.robots.empty();
  std::string out = std::string("<table><tr><th>request</th><th>category</th><th>arrival</th><th>start</th><th>finish</th><th>response</th>") +
                    (deadlines ? "<th>deadline</th>" : "") + (fleet ? "<th>robots</th>" : "") + "<th>status</th></tr>\n";
  auto t = [](double v) { return v < 0 ? std::string("–") : num(v); };
  for (const auto& r : run.schedule.entries)
    out += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{}{}<td>{}</td></tr>\n", detail::html_escape(lang::term_text(ts, r.task)),
                       detail::html_escape(r.category), t(r.arrival), t(r.start), t(r.finish), t(r.response),
                       deadlines ? "<td class=\"deadline\">" + detail::html_escape(deadline_note(r)) + "</td>" : std::string(),
                       fleet ? "<td class=\"robots\">" + detail::html_escape(robots_text(r.robots, run.robots)) + "</td>" : std::string(),
                       detail::html_escape(exec::status_name(r.status)) + (r.reason.empty() ? "" : ": " + detail::html_escape(r.reason)));
  const auto& tot = run.schedule.totals;
  out += fmt::format("<tr class=\"total\"><td>total response</td><td></td><td></td><td></td><td></td><td>{}</td>{}{}<td>{} done, {} impossible</td></tr>\n</table>\n",
                     num(tot.total_response), deadlines ? fmt::format("<td>{} met, {} missed</td>", tot.met, tot.missed) : std::string(),
                     fleet ? "<td></td>" : "", tot.done, tot.impossible);
  return out;
}

}  // namespace

// Each policy's response per category and in total, a yardstick's under them (the
// clairvoyant schedule, or the fleet's lower bound), and the ratio to it.
std::string against_table(const std::vector<exec::SimResult>& runs, const std::vector<exec::YardstickFigure>& figures, const std::string& css,
                          const std::string& heading, const std::string& method, const std::string& name, const std::string& yardstick_row) {
  std::string out = "<section class=\"" + css + "\"><h2>" + heading + "</h2>\n<p>" + detail::html_escape(method) +
                    "</p>\n<table><tr><th>policy</th><th>total response</th>";
  for (std::size_t i = 1; i < figures.size(); ++i) out += "<th>" + detail::html_escape(figures[i].category) + "</th>";
  out += "<th>ratio to " + name + " (total)</th></tr>\n";
  for (const auto& r : runs) {
    auto figs = exec::run_figures(r);
    out += "<tr><td>" + detail::html_escape(label_of(r)) + "</td>";
    for (const auto& f : figs) out += "<td>" + num(f.response) + "</td>";
    double q = exec::yardstick_ratio(figs[0].response, figures[0].response);
    out += "<td>" + (q < 0 ? std::string("∞") : fmt::format("{:.2f}", q)) + "</td></tr>\n";
  }
  out += "<tr class=\"total\"><td>" + yardstick_row + "</td>";
  for (const auto& f : figures) out += "<td>" + num(f.response) + "</td>";
  return out + "<td>1.00</td></tr>\n</table></section>\n";
}

std::string yardstick_table(const std::vector<exec::SimResult>& runs, const exec::Clairvoyant& y) {
  return against_table(runs, y.figures, "yardstick", "Against the clairvoyant schedule", y.method, "clairvoyant",
                       std::string("clairvoyant") + (y.exact ? "" : " (lower bound)"));
}

std::string run_html(const lang::TermStore& ts, const std::string& title, const std::vector<exec::SimResult>& runs,
                     const exec::Clairvoyant* yardstick, const exec::FleetBound* bound) {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>chop run — " + detail::html_escape(title) + "</title>\n<style>\n"
                    "body{font-family:sans-serif;margin:0;background:#f5f6f8;color:#222}header{background:#3b2a5c;color:#fff;padding:12px 20px}\n"
                    "section{background:#fff;margin:16px;padding:12px 16px;border:1px solid #dde}table{border-collapse:collapse;font-size:13px}\n"
                    "td,th{border-bottom:1px solid #eee;padding:3px 10px;text-align:left}tr.total td{font-weight:bold}\n"
                    ".legend span{display:inline-block;margin-right:14px;font-size:12px}\n</style></head><body>\n";
  out += "<header><b>chop run — " + detail::html_escape(title) + "</b> · " + std::to_string(runs.size()) + " policies under the same events" +
         (yardstick ? ", and the clairvoyant schedule" : "") +
         (!runs.empty() && !runs[0].robots.empty() ? " · " + std::to_string(runs[0].robots.size()) + " robots" : "") + "</header>\n";
  out += "<section class=\"legend\"><span>▼ arrival</span><span style=\"color:#7a1fa2\">│ preemption</span><span style=\"color:#9aa5b1\">┆ replan</span>"
         "<span style=\"color:#d93f3f\">■ emergency</span><span style=\"color:#f08c2a\">■ real-time</span><span style=\"color:#e8c53a\">■ daily</span>"
         "<span>□ failed action</span><span style=\"color:#9aa5b1\">▬ waiting</span></section>\n";
  std::vector<const exec::SimResult*> shown;
  for (const auto& run : runs) shown.push_back(&run);
  if (yardstick) {
    out += yardstick_table(runs, *yardstick);
    shown.push_back(&yardstick->run);
  }
  if (bound) out += against_table(runs, bound->figures, "bound", "Against a lower bound on any schedule of these robots", bound->method, "bound", "lower bound");
  for (const exec::SimResult* run : shown) {
    std::string name = label_of(*run);
    if (yardstick && run == &yardstick->run) name += yardstick->exact ? " (every event known in advance)" : " (best schedule found; the figures above are a lower bound)";
    out += fmt::format("<section class=\"policy\" id=\"policy-{}\"><h2>{}</h2>\n", slug(label_of(*run)), detail::html_escape(name));
    out += timeline(ts, *run);
    out += table(ts, *run);
    out += "</section>\n";
  }
  return out + "</body></html>\n";
}

}  // namespace chop::io
