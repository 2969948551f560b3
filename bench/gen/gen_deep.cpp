// gen_deep N
//
// A problem for bench/domains/deep.jshop whose decomposition is N levels deep:
// (descend N) expands to (!enter N) (descend N-1) (!leave N), so the task
// tree is a chain of N methods and the plan has 2N+1 steps.
#include "gen_common.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gen_deep N\n");
    return 2;
  }
  const long n = chop_bench::parse_count(argv[1], "N");
  std::printf("(defproblem deep_%ld deep\n ((level-limit %ld))\n ((descend %ld))\n)\n", n, n, n);
  return 0;
}
