// The public executive's heap as it serves many requests, without the server around it:
// requests are submitted in batches of 100 and every action is run to done at simulated
// times, as chop serve's executive would see them. Prints the heap in use (glibc's
// mallinfo2, which the server's RSS blurs with its threads' arenas) at every tenth.
//   executive_memory [REQUESTS (100000)] [KEEP_FINISHED (1000; 0: keep all)]
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "chop/executive.h"

int main(int argc, char** argv) {
  const int requests = argc > 1 ? std::atoi(argv[1]) : 100'000;
  const std::size_t keep = argc > 2 ? static_cast<std::size_t>(std::atol(argv[2])) : 1000;
  const std::string home = std::string(CHOP_SOURCE_DIR) + "/examples/home-dynamic/";
  chop::Executive ex;
  try {
    ex.load_domain_file(home + "domain.jshop");
    ex.load_problem_file(home + "problem.jshop");
    ex.load_priorities_file(home + "home.priorities");
    ex.load_durations_file(home + "home.durations");
    chop::ExecutiveOptions options;
    options.keep_log = false;  // as chop serve runs it
    options.keep_finished = keep;
    ex.start(options);
  } catch (const chop::Error& e) {
    std::fputs(e.diagnostic().rendered.c_str(), stderr);
    return 1;
  }
  const char* const tasks[] = {"(open_tv tv)", "(send_water person1)"};
  double t = 0;
  long actions = 0;
  std::printf("keep_finished %zu; heap in use at start: %zu KiB\n", keep, mallinfo2().uordblks / 1024);
  for (int submitted = 0; submitted < requests;) {
    for (int i = 0; i < 100; ++i, ++submitted) ex.submit(tasks[i % 2], t);
    while (std::optional<chop::Action> a = ex.next_action(t)) {
      t += a->duration;
      ex.done(a->id, t);
      ++actions;
    }
    if (submitted % (requests / 10) == 0) {
      chop::Schedule s = ex.schedule();
      std::printf("after %d requests and %ld actions: heap in use %zu KiB; held %zu, retired %zu, done %zu, impossible %zu\n", submitted, actions,
                  mallinfo2().uordblks / 1024, ex.requests().size(), s.retired, s.done, s.impossible);
    }
  }
  return 0;
}
