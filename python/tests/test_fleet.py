# Several robots from Python: chop.Executive names the robot of every action, request and
# event, next_action(robot) asks for one robot's next action, the concurrency rule holds
# (a running action's deletions at once, its additions when done), an emergency goes to
# the robot that finishes it first, and chop.Simulation runs the fleet's baselines.
import json

import chop
import pytest

from conftest import EXAMPLES

CAREHOME = EXAMPLES / "carehome"

# Rooms on a line one minute apart: dock - hall - kitchen - room1 - room2.
ROOMS = " ".join(
    f"(dist {a} {b} {abs(i - j)})"
    for i, a in enumerate(["dock", "hall", "kitchen", "room1", "room2"])
    for j, b in enumerate(["dock", "hall", "kitchen", "room1", "room2"])
    if a != b
)


def executive(atoms, tasks=""):
    ex = chop.Executive()
    ex.load_domain(CAREHOME / "domain.jshop")
    ex.load_problem_text(f"(defproblem p carehome ({atoms} {ROOMS}) ({tasks}))", "p.jshop")
    ex.load_priorities(CAREHOME / "carehome.priorities")
    ex.start()
    return ex


def test_the_emergency_goes_to_the_robot_that_finishes_it_first():
    ex = executive("(robot r1) (robot r2) (at r1 dock) (at r2 kitchen) (can-lift r1) (can-lift r2)"
                   " (resident-at anna room1) (on-floor anna)")
    assert ex.robots == ["r1", "r2"]
    fall = ex.submit("(emergency_fall anna)", time=0)
    assert ex.next_action("r1", time=0) is None
    action = ex.next_action("r2", time=0)
    assert (action.text, action.robot) == ("(!go r2 kitchen room1)", "r2")
    assert ex.request(fall).robot == "r2"
    assert ex.running_action("r2").id == action.id
    assert ex.running_action("r1") is None
    ex.done(action.id, time=2)
    t = 2
    while (a := ex.next_action("r2", time=t)) is not None:
        t += a.duration
        ex.done(a.id, time=t)
    assert ex.request(fall).state == "done"
    assert ex.request(fall).robots == ["r2"]
    assert [e.robot for e in ex.events() if e.kind == "start"] == ["r2", "r2", "r2"]


def test_a_running_action_deletes_at_once_and_adds_when_done():
    ex = executive("(robot r1) (robot r2) (at r1 kitchen) (at r2 dock) (can-carry r1) (hand-free r1) (obj-at cup kitchen)"
                   " (resident-at anna room1)", "(bring cup anna)")
    pick = ex.next_action("r1", time=0)
    assert pick.text == "(!pick r1 cup kitchen)"
    assert "(obj-at cup kitchen)" not in ex.world()
    assert "(holding r1 cup)" not in ex.world()
    ex.failed(pick.id, time=1)
    assert "(obj-at cup kitchen)" in ex.world()
    pick = ex.next_action("r1", time=1)
    ex.done(pick.id, time=2)
    assert "(holding r1 cup)" in ex.world()


def test_calls_must_name_a_robot_of_the_problem():
    ex = executive("(robot r1) (robot r2) (at r1 dock) (at r2 dock)")
    with pytest.raises(chop.StateError) as e:
        ex.next_action(time=0)
    assert e.value.kind == "robot_needed"
    with pytest.raises(chop.StateError) as e:
        ex.next_action("r9", time=0)
    assert e.value.kind == "unknown_robot"
    with pytest.raises(chop.StateError) as e:
        ex.submit("(switch_on tv)", time=0, robot="r9")
    assert e.value.kind == "unknown_robot"


def test_a_pinned_request_waits_for_its_robot():
    ex = executive("(robot r1) (robot r2) (at r1 room1) (at r2 dock) (device lamp room1)")
    lamp = ex.submit("(switch_on lamp)", time=0, robot="r2")
    assert ex.request(lamp).pinned == "r2"
    assert ex.next_action("r1", time=0) is None
    assert ex.next_action("r2", time=0).text == "(!go r2 dock room1)"


def test_the_simulation_runs_the_fleet_baselines():
    sim = chop.Simulation()
    sim.load_domain(CAREHOME / "domain.jshop")
    sim.load_problem(CAREHOME / "problem.jshop")
    sim.load_priorities(CAREHOME / "carehome.priorities")
    sim.load_durations(CAREHOME / "carehome.durations")
    sim.load_events(CAREHOME / "morning.events")
    runs = sim.run()
    assert [r.policy for r in runs] == ["priority", "one-robot", "quickest-finish"]
    assert all(row.robots for row in runs[0].schedule)
    assert {e.robot for e in runs[0].log if e.kind == "start"} == {"r1", "r2", "r3"}
    report = json.loads(sim.report("json"))
    assert report["robots"] == ["r1", "r2", "r3"]
    assert all(a["robot"] in ("r1", "r2", "r3") for a in report["actions"])
    assert report["bound"]["figures"][0]["response"] > 0
    with pytest.raises(chop.Error) as e:
        sim.run(["arrival"])
    assert "is for one robot" in e.value.message
