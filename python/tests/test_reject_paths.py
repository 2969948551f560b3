# The reject corpus (tests/lang/reject, tests/hddl/reject) through the Python module:
# chop.Session, chop.Executive and chop.Simulation each raise chop.Error with the
# position and message `chop check` prints for the same files (the C++ paths and the
# binary's subcommands: tests/lang/reject_paths_test.cpp). A JSHOP2 domain file goes
# also, with its problem naming two robots, through chop.Executive and chop.Simulation
# with several robots (docs/fleet.md).
import pathlib
import re

import chop
import pytest

from conftest import SOURCE, run_tool
from sexpr import read

JSHOP = SOURCE / "tests" / "lang" / "reject"
HDDL = SOURCE / "tests" / "hddl" / "reject"


def corpus():
    out = []
    for f in sorted(JSHOP.glob("*.jshop")):
        out.append((f"lang/{f.name}", SOURCE / "tests" / "lang" / "accept" / "base_domain.jshop", f) if f.name.startswith("problem_") else (f"lang/{f.name}", f, None))
    for f in sorted(HDDL.glob("*.hddl")):
        if f.name == "base_domain.hddl":
            continue
        out.append((f"hddl/{f.name}", HDDL / "base_domain.hddl", f) if f.name.startswith("p_") else (f"hddl/{f.name}", f, None))
    return out


def reaching_problem(domain, tmp, robots=False):
    """For a domain file: a problem requesting every task its methods define (so each
    method is reached, as by `chop check DOMAIN` alone); any problem for HDDL, whose
    domain errors come before the problem is read. With robots, its initial state names
    two robots."""
    if domain.suffix == ".hddl":
        text = "(define (problem p) (:domain any) (:htn :ordered-subtasks (and)) (:init))"
        path = tmp / (domain.stem + ".problem.hddl")
    else:
        try:
            forms = read(domain.read_text(errors="replace"))
            items = forms[0][2] if forms and isinstance(forms[0], list) and len(forms[0]) > 2 else []
            name = forms[0][1] if isinstance(forms[0][1], str) else "any"
        except (IndexError, TypeError):
            items, name = [], "any"
        tasks = []
        for item in items if isinstance(items, list) else []:
            if isinstance(item, list) and len(item) > 1 and item[0] == ":method" and isinstance(item[1], list):
                head = item[1]
                tasks.append("(" + " ".join([head[0]] + [f"c{i}" for i in range(len(head) - 1)]) + ")")
        atoms = "((robot r1) (robot r2))" if robots else "()"
        text = f"(defproblem reach {name} {atoms} ({' '.join(tasks)}))"
        path = tmp / (domain.stem + (".robots" if robots else "") + ".problem.jshop")
    path.write_text(text + "\n")
    return path


FIRST_ERROR = re.compile(r"^(.*):(\d+):(\d+): error: (.*)$", re.M)


def expected_error(domain, problem):
    """What `chop check DOMAIN PROBLEM` prints first (lang_reject_paths_test shows it is
    what `chop check DOMAIN` alone prints for a domain file, with the problem written)."""
    r = run_tool("check", domain, problem)
    assert r.returncode == 20, r.stderr
    m = FIRST_ERROR.search(r.stderr)
    assert m, r.stderr
    return m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)


def raised(fn):
    with pytest.raises(chop.Error) as e:
        fn()
    return e.value.file, e.value.line, e.value.column, e.value.message


@pytest.mark.parametrize("name,domain,problem", corpus(), ids=[c[0] for c in corpus()])
def test_every_python_path_raises_the_positioned_error_chop_check_prints(name, domain, problem, tmp_path):
    robots_problem = reaching_problem(domain, tmp_path, robots=True) if problem is None and domain.suffix == ".jshop" else None
    problem = problem or reaching_problem(domain, tmp_path)
    expected = expected_error(str(domain), str(problem))
    priorities = tmp_path / "none.priorities"
    priorities.write_text("(defpriorities none (:category any 1))\n")
    events = tmp_path / "none.events"
    events.write_text("(defevents none any)\n")

    def session():
        s = chop.Session()
        s.load_domain(str(domain))
        s.load_problem(str(problem))
        s.plan()

    def executive(problem=problem):
        ex = chop.Executive()
        ex.load_domain(str(domain))
        ex.load_problem(str(problem))
        ex.load_priorities(str(priorities))
        ex.start()

    def simulation(problem=problem):
        sim = chop.Simulation()
        sim.load_domain(str(domain))
        sim.load_problem(str(problem))
        sim.load_priorities(str(priorities))
        sim.load_events(str(events))
        sim.run()

    def session_texts():  # the text loaders name the file as given
        s = chop.Session()
        s.load_domain_text(pathlib.Path(domain).read_text(errors="surrogateescape"), str(domain))
        s.load_problem_text(pathlib.Path(problem).read_text(errors="surrogateescape"), str(problem))
        s.plan()

    paths = [("Session", session), ("Executive", executive), ("Simulation", simulation)]
    if robots_problem:
        paths += [("Executive, 2 robots", lambda: executive(robots_problem)), ("Simulation, 2 robots", lambda: simulation(robots_problem))]
    for path, fn in paths:
        assert raised(fn) == expected, f"{path} on {name}"
    if b"\0" not in domain.read_bytes() and all(b < 0x80 for b in domain.read_bytes()):
        assert raised(session_texts) == expected, f"Session.load_*_text on {name}"


def test_the_robots_problem_takes_the_fleet_paths(tmp_path):
    """On a domain the checks accept, the problem written with robots names both."""
    domain = SOURCE / "tests" / "lang" / "accept" / "base_domain.jshop"
    priorities = tmp_path / "none.priorities"
    priorities.write_text("(defpriorities none (:category any 1))\n")
    ex = chop.Executive()
    ex.load_domain(str(domain))
    ex.load_problem(str(reaching_problem(domain, tmp_path, robots=True)))
    ex.load_priorities(str(priorities))
    ex.start()
    assert ex.robots == ["r1", "r2"]


def test_the_corpus_holds_both_languages():
    names = [c[0] for c in corpus()]
    assert sum(n.startswith("lang/") for n in names) >= 70
    assert sum(n.startswith("hddl/") for n in names) >= 45
