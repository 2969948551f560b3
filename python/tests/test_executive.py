# The executive from Python makes the same decisions as `chop run` on the home-dynamic
# example: driven live as a robot loop would, its log is chop.Simulation's, and the
# simulation's report is what `chop run` prints.
import collections
import sys

import chop
import pytest

import sexpr
from conftest import EXAMPLES, run_tool

HOME = EXAMPLES / "home-dynamic"


def load(target, durations):
    target.load_domain(HOME / "domain.jshop")
    target.load_problem(HOME / "problem.jshop")
    target.load_priorities(HOME / "home.priorities")
    if durations:
        target.load_durations(HOME / "home.durations")


def morning_events():
    (defevents,) = sexpr.read((HOME / "morning.events").read_text())
    events = []
    for at in defevents[3:]:
        time, what = float(at[1]), at[2]
        events.append((time, what))
    return events


def change_of(what):
    add, delete = [], []
    for part in what:
        if isinstance(part, list) and part[0] == "add":
            add += [sexpr.text(a) for a in part[1:]]
        if isinstance(part, list) and part[0] == "del":
            delete += [sexpr.text(a) for a in part[1:]]
    return add, delete


def drive_morning(ex):
    """The robot loop in simulated time, as tests/exec/public_executive_test.cpp drives it:
    actions last their duration, events that come while one runs take effect at once."""
    events = morning_events()
    armed = collections.deque()
    nxt, t = 0, 0.0
    running, finish_at, fail_with = None, 0.0, None

    def end_running(when, failure):
        nonlocal running, fail_with
        if failure is not None:
            ex.failed(running.id, add=failure[0], delete=failure[1], time=when)
        else:
            ex.done(running.id, time=when)
        running, fail_with = None, None

    def apply(time, what):
        kind = what[0]
        if kind == "change":
            add, delete = change_of(what[1:])
            ex.update_world(add=add, delete=delete, time=time)
        elif kind == "fails":
            op, change = what[1], change_of(what[2:])
            if running is not None and running.name == op:
                end_running(time, change)
            else:
                armed.append((op, change))
                ex.note(f"the next {op} will fail", time=time)
        else:
            ex.submit(sexpr.text(what), time=time)

    while True:
        if running is None:
            while nxt < len(events) and events[nxt][0] <= t:
                apply(*events[nxt])
                nxt += 1
            running = ex.next_action(time=t)
            if running is None:
                if nxt == len(events):
                    break
                t = events[nxt][0]
                continue
            finish_at = t + running.duration
            for i, (op, change) in enumerate(armed):
                if op == running.name:
                    fail_with = change
                    del armed[i]
                    break
        elif nxt < len(events) and events[nxt][0] < finish_at:
            t = events[nxt][0]
            apply(*events[nxt])
            nxt += 1
        else:
            t = finish_at
            end_running(t, fail_with)
    return ex.events()


def simulate_morning(durations):
    sim = chop.Simulation()
    load(sim, durations)
    sim.load_events(HOME / "morning.events")
    return sim, sim.run(["priority"])


@pytest.mark.parametrize("durations", [False, True], ids=["costs", "durations"])
def test_live_loop_logs_what_the_simulation_logs(durations):
    ex = chop.Executive()
    load(ex, durations)
    ex.start()
    live = drive_morning(ex)
    _, (simulated,) = simulate_morning(durations)
    assert [(e.seq, e.time, e.kind, e.request, e.text) for e in live] == \
        [(e.seq, e.time, e.kind, e.request, e.text) for e in simulated.log]
    assert any(e.kind == "preempt" for e in live)
    a, b = ex.schedule(), simulated.schedule
    assert [(r.task, r.start, r.finish, r.state) for r in a] == [(r.task, r.start, r.finish, r.state) for r in b]
    assert a.total_response == b.total_response
    assert ex.idle


@pytest.mark.parametrize("durations", [False, True], ids=["costs", "durations"])
def test_simulation_report_is_what_chop_run_prints(durations):
    sim = chop.Simulation()
    load(sim, durations)
    sim.load_events(HOME / "morning.events")
    results = sim.run()
    assert [r.policy for r in results] == ["priority", "arrival", "jshop2"]
    args = ["run", HOME / "domain.jshop", HOME / "problem.jshop", "--priorities", HOME / "home.priorities",
            "--events", HOME / "morning.events"]
    if durations:
        args += ["--durations", HOME / "home.durations"]
    printed = run_tool(*args)
    assert printed.returncode == 0, printed.stderr
    assert sim.report("text") == printed.stdout


def test_subscribers_see_every_event_as_it_happens():
    ex = chop.Executive()
    load(ex, False)
    seen = []
    sub = ex.subscribe(seen.append)
    ex.start()
    drive_morning(ex)
    assert [e.seq for e in seen] == [e.seq for e in ex.events()]
    ex.unsubscribe(sub)


def test_an_exception_in_a_subscriber_is_raised_by_the_call_that_caused_it():
    ex = chop.Executive()
    load(ex, False)

    def boom(event):
        if event.kind == "arrive" and "send_water" in event.text:
            raise KeyError("no water today")

    ex.subscribe(boom)
    ex.start()
    with pytest.raises(KeyError, match="no water today"):
        ex.submit("(send_water person1)", time=1.0)
    # The executive went on: the request is there.
    assert any(r.task == "(send_water person1)" for r in ex.requests())


def test_state_errors():
    ex = chop.Executive()
    load(ex, False)
    with pytest.raises(chop.StateError) as e:
        ex.next_action()
    assert e.value.kind == "not_started"
    ex.start()
    with pytest.raises(chop.StateError) as e:
        ex.done(12345)
    assert e.value.kind in ("unknown_action", "not_running")
    with pytest.raises(chop.StateError) as e:
        ex.request(999)
    assert e.value.kind == "unknown_request"


def test_finished_requests_beyond_keep_finished_are_retired():
    ex = chop.Executive()
    load(ex, False)
    ex.start(keep_finished=1, submit_problem_tasks=False)
    first = ex.submit("(open_tv tv)", time=0.0)
    ex.submit("(open_tv tv)", time=0.0)
    t = 0.0
    while (a := ex.next_action(time=t)) is not None:
        t += 1.0
        ex.done(a.id, time=t)
    assert len(ex.requests()) == 1
    with pytest.raises(chop.StateError) as e:
        ex.request(first)
    assert e.value.kind == "retired"
    assert ex.cancel(first, time=t) is False


def test_deadlines_are_met_or_missed_and_a_bad_one_is_refused():
    ex = chop.Executive()
    load(ex, False)
    ex.start(submit_problem_tasks=False)
    easy = ex.submit("(open_tv tv)", time=0.0, deadline=100.0)
    hard = ex.submit("(send_water person1)", time=0.0, deadline=0.0)
    with pytest.raises(chop.Error):
        ex.submit("(open_tv tv)", time=0.0, deadline=-5.0)
    assert len(ex.requests()) == 2, "the refused request changed nothing"
    assert ex.request(easy).deadline == 100.0
    t = 0.0
    while (a := ex.next_action(time=t)) is not None:
        t += 1.0
        ex.done(a.id, time=t)
    rows = {r.request: r for r in ex.schedule()}
    assert rows[easy].met and not rows[easy].missed
    assert rows[hard].missed and rows[hard].lateness > 0
    s = ex.schedule()
    assert (s.deadlines, s.met, s.missed) == (2, 1, 1)


def test_cancel_and_world():
    ex = chop.Executive()
    load(ex, False)
    ex.start()
    r = ex.submit("(open_tv tv)", time=0.0)
    assert ex.cancel(r, time=0.5) is True
    assert ex.request(r).state == "cancelled"
    assert ex.cancel(r, time=0.6) is False
    ex.update_world(add=["(blocked kitchen)"], time=1.0)
    assert "(blocked kitchen)" in ex.world()


def test_a_python_function_that_raises_while_the_executive_plans():
    ex = chop.Executive()
    ex.load_domain_text("""(defdomain d ((:operator (!go ?x ?c) () () ())
                           (:method (trip ?x) ((assign ?c (call fare ?x))) ((!go ?x ?c)))))""", "d.jshop")
    ex.load_problem_text("(defproblem p d () ())", "p.jshop")

    def fare(place):
        if place == "moon":
            raise ValueError("no fare to the moon")
        return 3

    ex.function("fare", fare)
    ex.start()
    ok = ex.submit("(trip town)", time=0.0)
    action = ex.next_action(time=0.0)
    assert str(action) == "(!go town 3.0)"
    ex.done(action.id, time=1.0)
    bad = ex.submit("(trip moon)", time=2.0)
    with pytest.raises(ValueError, match="no fare to the moon"):
        ex.next_action(time=2.0)
    # The executive reported the request impossible, with chop's message, and goes on.
    request = ex.request(bad)
    assert request.state == "impossible"
    assert "user function 'fare' failed: ValueError: no fare to the moon" in request.reason
    assert "d.jshop:2:" in request.reason and "(trip moon)" in request.reason
    assert ex.next_action(time=3.0) is None
    assert ex.request(ok).state == "done"
