# Type stubs for chop (the extension chop._chop); docstrings are on the objects themselves.
import os
from typing import Callable, Iterator, Optional, Sequence, Union

PathLike = Union[str, "os.PathLike[str]"]
# What a user function sees and returns: str for symbols, float for numbers, list for lists.
Value = Union[str, float, list]

class Error(Exception):
    file: str
    line: int
    column: int
    message: str
    severity: str
    context: list[str]
    rendered: str

class StateError(Exception):
    kind: str  # "not_started", "unknown_request", "unknown_action", "not_running", "retired"

class Diagnostic:
    severity: str
    file: str
    line: int
    column: int
    message: str
    context: list[str]
    rendered: str

class Action:
    name: str
    args: list[str]
    cost: float

class TreeNode:
    task: str
    primitive: bool
    method: str
    branch: str
    step: Optional[int]
    action: Optional[Action]
    children: list[TreeNode]
    def walk(self) -> list[tuple[int, TreeNode]]: ...

class Plan:
    actions: list[Action]
    cost: float
    tree: list[TreeNode]
    def chain(self, action: int) -> list[str]: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[Action]: ...

class Stats:
    nodes: int
    backtracks: int
    satisfier_checks: int
    max_depth: int
    seconds: float
    pruned: int
    bound_improvements: int

class ScheduledTask:
    request: int
    task: str
    category: str
    rank: int
    position: int
    duration: float
    start: float
    finish: float
    waiting: float
    steps: list[int]

class CategoryTotal:
    category: str
    rank: int
    tasks: int
    waiting: float

class TaskSchedule:
    order: str  # "priority", "optimal", "spt", "request", "jshop2"
    plan: int
    planned: bool
    tasks: list[ScheduledTask]
    totals: list[CategoryTotal]
    total_waiting: float
    makespan: float
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[ScheduledTask]: ...

class Result:
    plans: list[Plan]
    status: str  # "complete", "time_limit", "node_limit", "depth_limit", "incomplete", "memory_limit"
    stats: Stats
    optimal: bool
    schedule: Optional[TaskSchedule]
    schedules: list[TaskSchedule]
    schedule_text: str
    notes: list[str]
    failures: list[str]
    warnings: list[Diagnostic]
    def __len__(self) -> int: ...
    def __bool__(self) -> bool: ...
    def __iter__(self) -> Iterator[Plan]: ...

PriorityTable = Union[PathLike, dict[str, tuple[int, dict[str, float]]]]

class Session:
    problem_count: int
    warnings: list[Diagnostic]
    def __init__(self) -> None: ...
    def load_domain(self, path: PathLike) -> None: ...
    def load_domain_text(self, text: str, name: str = "domain") -> None: ...
    def load_problem(self, path: PathLike) -> None: ...
    def load_problem_text(self, text: str, name: str = "problem") -> None: ...
    def function(self, name: str, fn: Callable[..., object]) -> None: ...
    def comparator(self, name: str, fn: Callable[[Value, Value], float]) -> None: ...
    def plan(self, max_plans: Optional[int] = 1, time_limit: Optional[float] = None, node_limit: Optional[int] = None,
             max_depth: Optional[int] = 1000000, optimize_cost: bool = False, *, priorities: Optional[PriorityTable] = None,
             order: str = "table", durations: str = "table", compare: bool = False, problem: int = 0) -> Result: ...

class ExecAction:
    id: int
    text: str
    name: str
    args: list[str]
    cost: float
    duration: float
    request: int
    start: float
    robot: str  # "" with one implicit robot

class Request:
    id: int
    task: str
    category: str
    rank: int
    table_time: float
    state: str  # "waiting", "running", "done", "impossible", "cancelled"
    arrival: float
    start: float
    finish: float
    reason: str
    actions: int
    failures: int
    preemptions: int
    deadline: float  # -1: none
    robot: str         # several robots: the one it is given to now ("" when none)
    robots: list[str]  # several robots: those that ran its actions
    pinned: str        # several robots: the only one that may serve it ("" when any)

class Event:
    seq: int
    time: float
    kind: str
    request: int
    text: str
    robot: str  # several robots: the robot concerned ("" when none)

class ScheduleRow:
    request: int
    task: str
    category: str
    rank: int
    state: str
    arrival: float
    start: float
    finish: float
    response: float
    projected: bool
    reason: str
    actions: int
    failures: int
    preemptions: int
    deadline: float  # -1: none
    met: bool
    missed: bool
    lateness: float
    robots: list[str]  # several robots: those that worked on it
    robot: str         # several robots: the one it is given to, while unfinished

class Schedule:
    policy: str
    rows: list[ScheduleRow]
    requests: int
    done: int
    impossible: int
    cancelled: int
    unfinished: int
    total_response: float
    mean_response: float
    max_response: float
    makespan: float
    retired: int
    deadlines: int
    met: int
    missed: int
    total_lateness: float
    def __iter__(self) -> Iterator[ScheduleRow]: ...
    def __len__(self) -> int: ...

class PlannedStep:
    action: str
    request: int
    cost: float
    duration: float
    running: bool
    robot: str  # several robots: the robot that will run it

class TaskKind:
    name: str
    arity: int
    category: str
    rank: int
    table_time: float

class Executive:
    started: bool
    warnings: list[Diagnostic]
    running: Optional[ExecAction]
    robots: list[str]  # [] with one implicit robot
    idle: bool
    now: float
    def __init__(self) -> None: ...
    def load_domain(self, path: PathLike) -> None: ...
    def load_domain_text(self, text: str, name: str = "domain") -> None: ...
    def load_problem(self, path: PathLike) -> None: ...
    def load_problem_text(self, text: str, name: str = "problem") -> None: ...
    def load_priorities(self, path: PathLike) -> None: ...
    def load_priorities_text(self, text: str, name: str = "priorities") -> None: ...
    def load_durations(self, path: PathLike) -> None: ...
    def load_durations_text(self, text: str, name: str = "durations") -> None: ...
    def function(self, name: str, fn: Callable[..., object]) -> None: ...
    def comparator(self, name: str, fn: Callable[[Value, Value], float]) -> None: ...
    def start(self, *, policy: str = "priority", order: str = "table", preempt_rank: int = 1, submit_problem_tasks: bool = True,
              keep_log: bool = True, replan_every_action: bool = False, node_limit: int = 200000, time_limit: Optional[float] = None,
              max_depth: int = 1000000, keep_finished: int = 0, robot_predicate: str = "robot") -> None: ...
    def submit(self, task: str, *, time: Optional[float] = None, source: str = "request", deadline: Optional[float] = None,
               robot: str = "") -> int: ...
    def cancel(self, request: int, *, time: Optional[float] = None) -> bool: ...
    def next_action(self, robot: str = "", *, time: Optional[float] = None) -> Optional[ExecAction]: ...
    def running_action(self, robot: str) -> Optional[ExecAction]: ...
    def running_actions(self) -> list[ExecAction]: ...
    def done(self, action: int, *, time: Optional[float] = None) -> None: ...
    def failed(self, action: int, *, add: Sequence[str] = ..., delete: Sequence[str] = ..., time: Optional[float] = None, why: str = "") -> None: ...
    def update_world(self, *, add: Sequence[str] = ..., delete: Sequence[str] = ..., time: Optional[float] = None, source: str = "world",
                     robot: str = "") -> None: ...
    def set_in_service(self, robot: str, in_service: bool, *, time: Optional[float] = None) -> None: ...
    def in_service(self, robot: str) -> bool: ...
    def note(self, text: str, *, time: Optional[float] = None) -> None: ...
    def requests(self) -> list[Request]: ...
    def request(self, id: int) -> Request: ...
    def schedule(self) -> Schedule: ...
    def plan(self) -> list[PlannedStep]: ...
    def world(self) -> list[str]: ...
    def events(self) -> list[Event]: ...
    def task_kinds(self) -> list[TaskKind]: ...
    def subscribe(self, handler: Callable[[Event], object]) -> int: ...
    def unsubscribe(self, subscription: int) -> None: ...

class SimulationResult:
    policy: str
    log: list[Event]
    schedule: Schedule
    replans: int
    stopped: bool

class Simulation:
    warnings: list[Diagnostic]
    def __init__(self) -> None: ...
    def load_domain(self, path: PathLike) -> None: ...
    def load_problem(self, path: PathLike) -> None: ...
    def load_priorities(self, path: PathLike) -> None: ...
    def load_durations(self, path: PathLike) -> None: ...
    def load_events(self, path: PathLike) -> None: ...
    def function(self, name: str, fn: Callable[..., object]) -> None: ...
    def comparator(self, name: str, fn: Callable[[Value, Value], float]) -> None: ...
    def run(self, policies: Sequence[str] = (), *, order: str = "table", preempt_rank: int = 1,
            replan_every_action: bool = False, node_limit: int = 200000, time_limit: Optional[float] = None,
            max_depth: int = 1000000) -> list[SimulationResult]: ...
    def report(self, format: str = "text") -> str: ...
