// The priority table reader: an accepted table and a corpus of rejected ones, each
// message pinned whole with its position.
#include <gtest/gtest.h>

#include "lang/loader.h"
#include "priority/table.h"

namespace chop::priority {
namespace {

std::string error_of(const std::string& text) {
  try {
    read_priorities_text("t.priorities", text);
  } catch (const diag::InputError& e) {
    return diag::render(e.diagnostic());
  }
  return "no error";
}

TEST(PriorityTable, ReadsCategoriesRanksAndTimes) {
  PriorityTable t = read_priorities_text("t.priorities",
                                         "; comment\n(defpriorities Home\n  (:category emergency 1 (emergency_fall 5) (Emergency_Help 10))\n"
                                         "  (:category daily 3 (cleanhouse 60.5)))\n");
  EXPECT_EQ(t.name, "home");
  ASSERT_EQ(t.categories().size(), 2u);
  EXPECT_EQ(t.categories()[1].name, "daily");
  EXPECT_EQ(t.categories()[1].rank, 3);
  TaskPriority p = t.find("emergency_help");
  ASSERT_NE(p.category, nullptr);
  EXPECT_EQ(p.category->name, "emergency");
  EXPECT_EQ(p.entry->time, 10.0);
  EXPECT_EQ(t.find("cleanhouse").entry->time, 60.5);
  EXPECT_EQ(t.find("open_tv").category, nullptr);
}

TEST(PriorityTable, EmptyCategoryAndTableAreAccepted) {
  PriorityTable t = read_priorities_text("t.priorities", "(defpriorities none (:category idle 4))");
  ASSERT_EQ(t.categories().size(), 1u);
  EXPECT_TRUE(t.categories()[0].tasks.empty());
  EXPECT_TRUE(read_priorities_text("t.priorities", "(defpriorities empty)").categories().empty());
}

TEST(PriorityTable, TaskListedTwiceGivesBothPositions) {
  EXPECT_EQ(error_of("(defpriorities p\n (:category a 1 (open_tv 1))\n (:category b 2 (open_tv 2)))"),
            "t.priorities:3:17: error: task 'open_tv' is listed twice\n"
            "   (:category b 2 (open_tv 2)))\n"
            "                  ^\n"
            "  t.priorities:2:17: first listed here\n");
  EXPECT_EQ(error_of("(defpriorities p (:category a 1 (x 1) (x 2)))"),
            "t.priorities:1:39: error: task 'x' is listed twice\n"
            "  (defpriorities p (:category a 1 (x 1) (x 2)))\n"
            "                                        ^\n"
            "  t.priorities:1:33: first listed here\n");
}

TEST(PriorityTable, RejectedTables) {
  EXPECT_EQ(error_of("(defdomain p)"),
            "t.priorities:1:2: error: expected 'defpriorities', found symbol 'defdomain'\n"
            "  (defdomain p)\n"
            "   ^\n");
  EXPECT_EQ(error_of("(defpriorities p (:category a 0 (x 1)))"),
            "t.priorities:1:31: error: expected a rank (a whole number, 1 for the highest priority), found number 0\n"
            "  (defpriorities p (:category a 0 (x 1)))\n"
            "                                ^\n");
  EXPECT_EQ(error_of("(defpriorities p (:category a 1.5))"),
            "t.priorities:1:31: error: expected a rank (a whole number, 1 for the highest priority), found number 1.5\n"
            "  (defpriorities p (:category a 1.5))\n"
            "                                ^\n");
  EXPECT_EQ(error_of("(defpriorities p (:category a 1 (x)))"),
            "t.priorities:1:33: error: expected the execution time of 'x' before ')' closing this list\n"
            "  (defpriorities p (:category a 1 (x)))\n"
            "                                  ^\n");
  EXPECT_EQ(error_of("(defpriorities p (:category a 1 (x fast)))"),
            "t.priorities:1:36: error: expected an execution time (a number, 0 or more), found symbol 'fast'\n"
            "  (defpriorities p (:category a 1 (x fast)))\n"
            "                                     ^\n");
  EXPECT_EQ(error_of("(defpriorities p (:category a 1 (x -2)))"),
            "t.priorities:1:36: error: expected an execution time (a number, 0 or more), found number -2\n"
            "  (defpriorities p (:category a 1 (x -2)))\n"
            "                                     ^\n");
  EXPECT_EQ(error_of("(defpriorities p (:category a 1 (x 1 2)))"),
            "t.priorities:1:38: error: expected ')' after the execution time of 'x', found number 2\n"
            "  (defpriorities p (:category a 1 (x 1 2)))\n"
            "                                       ^\n");
  EXPECT_EQ(error_of("(defpriorities p (category a 1))"),
            "t.priorities:1:19: error: expected ':category', found symbol 'category'\n"
            "  (defpriorities p (category a 1))\n"
            "                    ^\n");
  EXPECT_EQ(error_of("(defpriorities p (:category ?a 1))"),
            "t.priorities:1:29: error: expected a category name, found symbol '?a'\n"
            "  (defpriorities p (:category ?a 1))\n"
            "                              ^\n");
  EXPECT_EQ(error_of("(defpriorities p (:category a 1 ((x) 1)))"),
            "t.priorities:1:34: error: expected a task name, found a list\n"
            "  (defpriorities p (:category a 1 ((x) 1)))\n"
            "                                   ^\n");
  EXPECT_EQ(error_of("(defpriorities p (:category a 1) (:category a 2))"),
            "t.priorities:1:34: error: category 'a' is defined twice\n"
            "  (defpriorities p (:category a 1) (:category a 2))\n"
            "                                   ^\n"
            "  t.priorities:1:18: first defined here\n");
  EXPECT_EQ(error_of("(defpriorities p) (defpriorities q)"),
            "t.priorities:1:19: error: expected the end of the file after the priority table, found a list\n"
            "  (defpriorities p) (defpriorities q)\n"
            "                    ^\n");
  EXPECT_EQ(error_of(""), "t.priorities:1:1: error: expected '(defpriorities name (:category ...) ...)', found the end of the file\n  \n  ^\n");
}

TEST(PriorityTable, UnknownNamesAreWarnings) {
  lang::Model model;
  diag::DiagnosticSink sink;
  lang::load_domain_text(model, "d.jshop", "(defdomain d ((:operator (!go) () () ()) (:method (tour) () ((!go)))))", sink);
  PriorityTable t = read_priorities_text("t.priorities", "(defpriorities p (:category a 1 (tour 1) (!go 1) (dance 2)))");
  check_priorities(t, model, sink);
  ASSERT_EQ(sink.items().size(), 1u);
  EXPECT_EQ(diag::render(sink.items()[0]),
            "t.priorities:1:50: warning: 'dance' is neither a compound task nor an operator of domain 'd'\n"
            "  (defpriorities p (:category a 1 (tour 1) (!go 1) (dance 2)))\n"
            "                                                   ^\n");
}

}  // namespace
}  // namespace chop::priority
