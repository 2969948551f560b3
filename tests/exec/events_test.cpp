// The events and durations readers: an accept corpus, and a reject corpus with whole
// messages and positions.
#include <gtest/gtest.h>

#include "exec/events.h"
#include "lang/printer.h"

namespace chop::exec {
namespace {

std::string error_of(const std::string& text) {
  lang::TermStore terms;
  try {
    read_events_text("ev.events", text, terms);
  } catch (const diag::InputError& e) {
    return diag::render(e.diagnostic());
  }
  return "no error";
}

std::string durations_error(const std::string& text) {
  try {
    read_durations_text("d.durations", text);
  } catch (const diag::InputError& e) {
    return diag::render(e.diagnostic());
  }
  return "no error";
}

TEST(Events, ReadsRequestsFailuresAndChangesInTimeOrder) {
  lang::TermStore terms;
  EventsFile f = read_events_text("ev.events",
                                  "(defevents Morning home\n"
                                  "  (at 12 (fails !Vacuum (add (blocked kitchen)) (del (dirty kitchen)) (add (x 1))))\n"
                                  "  (at 0 (cleanhouse house))\n"
                                  "  (at 4 (change (del (at cup1 kitchen)) (add (at cup1 hall))))\n"
                                  "  (at 4 (send_water person1)))\n",
                                  terms);
  EXPECT_EQ(f.name, "morning");
  EXPECT_EQ(f.domain, "home");
  ASSERT_EQ(f.events.size(), 4u);
  EXPECT_EQ(f.events[0].kind, EventKind::REQUEST);
  EXPECT_EQ(lang::term_text(terms, f.events[0].task), "(cleanhouse house)");
  EXPECT_EQ(f.events[1].kind, EventKind::CHANGE);
  EXPECT_EQ(f.events[1].time, 4);
  EXPECT_EQ(lang::term_text(terms, f.events[1].change.del.at(0)), "(at cup1 kitchen)");
  EXPECT_EQ(lang::term_text(terms, f.events[1].change.add.at(0)), "(at cup1 hall)");
  EXPECT_EQ(f.events[2].kind, EventKind::REQUEST);  // same time: file order kept
  EXPECT_EQ(f.events[3].kind, EventKind::FAIL);
  EXPECT_EQ(terms.symbols().name(f.events[3].op), "!vacuum");
  EXPECT_EQ(f.events[3].change.add.size(), 2u);
  EXPECT_EQ(f.events[3].change.del.size(), 1u);
  EXPECT_EQ(f.events[3].pos.to_string(), "ev.events:2:3");
  EXPECT_TRUE(read_events_text("e", "(defevents empty home)", terms).events.empty());
}

TEST(Events, RejectsWithWholeMessages) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"", "ev.events:1:1: error: expected '(defevents name domain (at time what)...)', found the end of the file\n"
            "  \n"
            "  ^\n"},
      {"(defproblem p home)", "ev.events:1:2: error: expected 'defevents', found symbol 'defproblem'\n"
                              "  (defproblem p home)\n"
                              "   ^\n"},
      {"(defevents m)", "ev.events:1:1: error: expected the name of the domain before ')' closing this list\n"
                        "  (defevents m)\n"
                        "  ^\n"},
      {"(defevents m home\n  (at -1 (cleanhouse house)))", "ev.events:2:7: error: expected a time (a number, 0 or more), found number -1\n"
                                                          "    (at -1 (cleanhouse house)))\n"
                                                          "        ^\n"},
      {"(defevents m home\n  (when 3 (cleanhouse house)))", "ev.events:2:4: error: expected 'at', found symbol 'when'\n"
                                                           "    (when 3 (cleanhouse house)))\n"
                                                           "     ^\n"},
      {"(defevents m home (at 3))", "ev.events:1:19: error: expected a request, '(fails ...)' or '(change ...)' before ')' closing this list\n"
                                    "  (defevents m home (at 3))\n"
                                    "                    ^\n"},
      {"(defevents m home (at 3 cleanhouse))", "ev.events:1:25: error: expected a request '(task args...)', '(fails !operator ...)' or '(change ...)', found symbol 'cleanhouse'\n"
                                               "  (defevents m home (at 3 cleanhouse))\n"
                                               "                          ^\n"},
      {"(defevents m home (at 3 (cleanhouse ?h)))", "ev.events:1:37: error: expected a constant (events hold no variables or keywords), found symbol '?h'\n"
                                                    "  (defevents m home (at 3 (cleanhouse ?h)))\n"
                                                    "                                      ^\n"},
      {"(defevents m home (at 3 (fails vacuum)))", "ev.events:1:32: error: expected an operator name '!name', found symbol 'vacuum'\n"
                                                   "  (defevents m home (at 3 (fails vacuum)))\n"
                                                   "                                 ^\n"},
      {"(defevents m home (at 3 (fails !vacuum (put (blocked kitchen)))))", "ev.events:1:40: error: expected '(add atoms...)' or '(del atoms...)', found a list\n"
                                                                            "  (defevents m home (at 3 (fails !vacuum (put (blocked kitchen)))))\n"
                                                                            "                                         ^\n"},
      {"(defevents m home (at 3 (change (add blocked))))", "ev.events:1:38: error: expected an atom '(predicate args...)', found symbol 'blocked'\n"
                                                           "  (defevents m home (at 3 (change (add blocked))))\n"
                                                           "                                       ^\n"},
      {"(defevents m home (at 3 (change)))", "ev.events:1:25: error: expected '(add atoms...)' or '(del atoms...)' before ')' closing this list\n"
                                             "  (defevents m home (at 3 (change)))\n"
                                             "                          ^\n"},
      {"(defevents m home (at 3 (x) (y)))", "ev.events:1:29: error: expected ':deadline time', ':robot name' or ')' closing the request at time 3, found a list\n"
                                            "  (defevents m home (at 3 (x) (y)))\n"
                                            "                              ^\n"},
      {"(defevents m home) (more)", "ev.events:1:20: error: expected the end of the file after the events, found a list\n"
                                    "  (defevents m home) (more)\n"
                                    "                     ^\n"},
  };
  for (const auto& c : cases) EXPECT_EQ(error_of(c.text), c.message) << c.text;
}

TEST(Events, ReadsDeadlinesOfRequests) {
  lang::TermStore terms;
  EventsFile f = read_events_text("ev.events",
                                  "(defevents m home\n"
                                  "  (at 5 (open_tv tv) :deadline 20)\n"
                                  "  (at 6 (send_water person1) :DEADLINE 6)\n"
                                  "  (at 7 (cleanhouse house)))\n",
                                  terms);
  ASSERT_EQ(f.events.size(), 3u);
  EXPECT_EQ(lang::term_text(terms, f.events[0].task), "(open_tv tv)");
  EXPECT_EQ(f.events[0].deadline, 20);
  EXPECT_EQ(f.events[1].deadline, 6);  // due at arrival: allowed
  EXPECT_EQ(f.events[2].deadline, -1);
}

TEST(Events, RejectsBadDeadlinesWithWholeMessages) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"(defevents m home\n  (at 5 (open_tv tv) :deadline))", "ev.events:2:3: error: expected the time of the deadline after ':deadline' before ')' closing this list\n"
                                                              "    (at 5 (open_tv tv) :deadline))\n"
                                                              "    ^\n"},
      {"(defevents m home (at 5 (open_tv tv) :deadline soon))", "ev.events:1:48: error: expected a deadline (the time the request should be done by), found symbol 'soon'\n"
                                                                "  (defevents m home (at 5 (open_tv tv) :deadline soon))\n"
                                                                "                                                 ^\n"},
      {"(defevents m home (at 5 (open_tv tv) :deadline 3))", "ev.events:1:48: error: expected a deadline at or after the request's arrival at 5, found number 3\n"
                                                             "  (defevents m home (at 5 (open_tv tv) :deadline 3))\n"
                                                             "                                                 ^\n"},
      {"(defevents m home (at 5 (open_tv tv) :due 9))", "ev.events:1:38: error: expected ':deadline time', ':robot name' or ')' closing the request at time 5, found symbol ':due'\n"
                                                        "  (defevents m home (at 5 (open_tv tv) :due 9))\n"
                                                        "                                       ^\n"},
      {"(defevents m home (at 5 (open_tv tv) :deadline 9 :deadline 10))", "ev.events:1:50: error: expected ':robot name' or ')' closing the request at time 5, found symbol ':deadline'\n"
                                                                          "  (defevents m home (at 5 (open_tv tv) :deadline 9 :deadline 10))\n"
                                                                          "                                                   ^\n"},
      {"(defevents m home (at 5 (change (add (dirty hall))) :deadline 9))", "ev.events:1:53: error: expected ':robot name' or ')' closing the event at time 5, found symbol ':deadline'\n"
                                                                            "  (defevents m home (at 5 (change (add (dirty hall))) :deadline 9))\n"
                                                                            "                                                      ^\n"},
  };
  for (const auto& c : cases) EXPECT_EQ(error_of(c.text), c.message) << c.text;
}

TEST(Durations, ReadsAndRejects) {
  Durations d = read_durations_text("d", "(defdurations home (!move 0) (!Vacuum 5))");
  EXPECT_EQ(d.name, "home");
  EXPECT_EQ(d.by_operator.at("!move"), 0);
  EXPECT_EQ(d.by_operator.at("!vacuum"), 5);
  EXPECT_EQ(durations_error("(defdurations home (move 0))"), "d.durations:1:21: error: expected an operator name '!name', found symbol 'move'\n"
                                                             "  (defdurations home (move 0))\n"
                                                             "                      ^\n");
  EXPECT_EQ(durations_error("(defdurations home (!move fast))"), "d.durations:1:27: error: expected a duration (a number, 0 or more), found symbol 'fast'\n"
                                                                 "  (defdurations home (!move fast))\n"
                                                                 "                            ^\n");
  EXPECT_EQ(durations_error("(defdurations home (!move 1)\n  (!move 2))"), "d.durations:2:3: error: operator '!move' is listed twice\n"
                                                                          "    (!move 2))\n"
                                                                          "    ^\n"
                                                                          "  d.durations:1:20: first listed here\n");
}

}  // namespace
}  // namespace chop::exec
