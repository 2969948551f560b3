// The priority table: task categories with a rank (1 highest) and each task's
// execution time, read from a `(defpriorities name (:category c rank (task time)...)...)` file.
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "diag/diagnostic.h"
#include "lang/model.h"
#include "sexpr/reader.h"

namespace chop::priority {

struct TaskTime {
  std::string task;  // compound task or operator name, lower-cased
  double time = 0.0; // execution time (the paper uses minutes)
  diag::SourcePos pos;
};

struct Category {
  std::string name;
  int rank = 0;  // 1 is the highest priority
  diag::SourcePos pos;
  std::vector<TaskTime> tasks;
};

struct TaskPriority {
  const Category* category = nullptr;
  const TaskTime* entry = nullptr;
};

class PriorityTable {
public:
  std::string name;
  diag::SourcePos pos;

  const std::vector<Category>& categories() const { return categories_; }
  // The category and time of a task name; both null when the table does not list it.
  TaskPriority find(std::string_view task) const;

  // Adds a category; throws InputError on a duplicate category or task.
  void add(Category c);

private:
  std::vector<Category> categories_;
  // task name -> (category index, task index within it)
  std::unordered_map<std::string, std::pair<std::size_t, std::size_t>> index_;
};

// Throw diag::InputError on malformed input: "file:line:col: error: expected ..., found ...".
PriorityTable read_priorities(const sexpr::Tree& tree);
PriorityTable read_priorities_file(const std::string& path);
PriorityTable read_priorities_text(std::string name, std::string text);

// Warns about listed names that are neither a compound task nor an operator of the domain.
void check_priorities(const PriorityTable& table, const lang::Model& model, diag::DiagnosticSink& sink);

}  // namespace chop::priority
