// The executive on the home-dynamic example: the time of one replan after an event,
// and a 10,000-event run (log off) with the memory it holds.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <random>

#include "exec/events.h"
#include "exec/simulation.h"
#include "lang/loader.h"
#include "priority/table.h"

namespace {

using namespace chop;

std::string example(const std::string& f) { return std::string(CHOP_SOURCE_DIR) + "/examples/home-dynamic/" + f; }

struct Home {
  lang::Model model;
  priority::PriorityTable table;
  logic::FunctionTable functions;
  Home() {
    diag::DiagnosticSink sink;
    lang::load_domain_file(model, example("domain.jshop"), sink);
    lang::load_problem_file(model, example("problem.jshop"), sink);
    table = priority::read_priorities_file(example("home.priorities"));
  }
  lang::TermId term(const std::string& t) {
    return exec::read_events_text("t", "(defevents t home-dynamic (at 0 " + t + "))", *model.terms).events.at(0).task;
  }
  const lang::ProblemPart& part() const { return model.problems.at(0).parts.at(0); }
};

double rss_mib() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

// Three requests open (cleaning, water, TV); each iteration is one world change and
// the replan it causes at the next action boundary.
void BM_ReplanPerEvent(benchmark::State& st) {
  Home h;
  exec::ExecutiveOptions eo;
  eo.log = false;
  exec::Executive ex(h.model, h.functions, &h.table, h.part().atoms, eo);
  ex.submit(h.term("(cleanhouse house)"), 0);
  ex.submit(h.term("(send_water person1)"), 0);
  ex.submit(h.term("(open_tv tv)"), 0);
  exec::WorldChange toggle;
  toggle.add.push_back(h.term("(dirty hall)"));
  double t = 0;
  for (auto _ : st) {
    ex.change_world(toggle, t);
    auto a = ex.next_action(t);  // replans
    benchmark::DoNotOptimize(a);
    ex.action_failed({}, t);     // stay at this boundary: nothing changes
    t += 1;
  }
  st.counters["replans"] = static_cast<double>(ex.stats().replans);
  st.counters["max_replan_us"] = ex.stats().max_replan_seconds * 1e6;
  st.counters["mean_replan_us"] = ex.stats().replan_seconds * 1e6 / static_cast<double>(ex.stats().replans);
}
BENCHMARK(BM_ReplanPerEvent)->Unit(benchmark::kMicrosecond);

std::vector<exec::Event> random_events(Home& h, std::size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<lang::TermId> tasks{h.term("(cleanhouse house)"), h.term("(open_tv tv)"), h.term("(send_water person2)"), h.term("(emergency_fall person2)")};
  std::vector<lang::TermId> atoms{h.term("(dirty hall)"), h.term("(dirty kitchen)"), h.term("(dirty bedroom)"), h.term("(on-floor person2)"), h.term("(blocked kitchen)")};
  lang::SymbolId vacuum = h.model.terms->symbols().intern("!vacuum");
  std::vector<exec::Event> out;
  for (std::size_t i = 0; i < n; ++i) {
    exec::Event e;
    e.time = static_cast<double>(i) * 4.0;
    int k = std::uniform_int_distribution<int>(0, 9)(rng);
    lang::TermId atom = atoms[std::uniform_int_distribution<std::size_t>(0, atoms.size() - 1)(rng)];
    if (k < 5) {
      e.kind = exec::EventKind::REQUEST;
      e.task = tasks[std::uniform_int_distribution<std::size_t>(0, tasks.size() - 1)(rng)];
    } else if (k < 7) {
      e.kind = exec::EventKind::FAIL;
      e.op = vacuum;
      e.change.add.push_back(atom);
    } else {
      e.kind = exec::EventKind::CHANGE;
      (k < 9 ? e.change.add : e.change.del).push_back(atom);
    }
    out.push_back(e);
  }
  return out;
}

void BM_TenThousandEvents(benchmark::State& st) {
  Home h;
  auto events = random_events(h, static_cast<std::size_t>(st.range(0)), 7);
  exec::SimOptions so;
  so.log = false;
  double before = rss_mib();
  std::size_t terms_before = h.model.terms->size();
  exec::SimResult r;
  for (auto _ : st) {
    r = exec::simulate(h.model, h.functions, &h.table, h.part().atoms, {}, events, so);
    benchmark::DoNotOptimize(r);
  }
  st.counters["events"] = static_cast<double>(events.size());
  st.counters["actions"] = static_cast<double>(r.actions.size());
  st.counters["replans"] = static_cast<double>(r.stats.replans);
  st.counters["mean_replan_us"] = r.stats.replan_seconds * 1e6 / static_cast<double>(std::max<uint64_t>(1, r.stats.replans));
  st.counters["max_replan_us"] = r.stats.max_replan_seconds * 1e6;
  st.counters["done"] = static_cast<double>(r.schedule.totals.done);
  st.counters["impossible"] = static_cast<double>(r.schedule.totals.impossible);
  st.counters["rss_growth_mib"] = rss_mib() - before;
  st.counters["new_terms"] = static_cast<double>(h.model.terms->size() - terms_before);
}
BENCHMARK(BM_TenThousandEvents)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
