# Planning releases the GIL: another Python thread keeps running during a long plan.
import threading
import time

import chop

# Six choices of one of eight items each, then an action whose precondition never holds:
# the search visits every combination before it reports that there is no plan.
DOMAIN = """(defdomain choose
  ((:operator (!take ?x) ((item ?x)) () ())
   (:operator (!impossible) ((never)) () ())
   (:method (choose) ((item ?x)) ((!take ?x)))
   (:method (all) () ((choose) (choose) (choose) (choose) (choose) (choose) (!impossible)))))"""
PROBLEM = "(defproblem p choose ((item a) (item b) (item c) (item d) (item e) (item f) (item g) (item h)) ((all)))"


def test_another_thread_runs_while_a_long_plan_runs():
    s = chop.Session()
    s.load_domain_text(DOMAIN)
    s.load_problem_text(PROBLEM)
    count = 0
    stop = False
    running = threading.Event()

    def spin():
        nonlocal count
        running.set()
        while not stop:
            count += 1

    t = threading.Thread(target=spin)
    t.start()
    running.wait()
    before = count
    started = time.perf_counter()
    try:
        result = s.plan()
        seconds = time.perf_counter() - started
        during = count - before
    finally:  # the spinning thread would keep the test process alive
        stop = True
        t.join()
    assert result.plans == [] and result.status == "complete"
    assert result.stats.nodes > 100_000
    # Holding the GIL, the spinning thread would get a switch interval (5 ms) or so.
    assert seconds > 0.05
    assert during > 10_000, f"the other thread counted {during} in {seconds:.3f} s of planning"
