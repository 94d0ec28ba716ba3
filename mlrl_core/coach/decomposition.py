"""The coach task decomposition loop (S6, Takahashi, Hikita & Asada 2003), one instructed task at a time.

The paper's procedure, as this file runs it:

1) find module-unavailable areas in the instructions and regard them as unknown subtasks (`availability.py`);
2) assign a new learning module:
   a) list the subgoal candidates: the ends of the unknown segments (an instruction's end is the task goal);
   b) decompose the state space into subspaces of two variables;
   c) check all subspaces and select the one where the candidates reach a certain area best (`subspaces.py`);
   d) generate a learning module with that subspace as its state space and that area as its goal, learned from
      the instructions' macro transitions plus, if the caller supplies it, self-practice;
3) check the areas where the assigned modules are available;
4) exit if the modules cover all segments of the instructed behaviour, else go to 1.

Then one upper module per task, on the pattern of the modules the task uses, with the pattern at the
instructions' ends as its goal. Familiar subtasks need no new module: an existing module that is available
along them covers them in step 1. Every decision goes into the task's report.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..actions import Modules, Primitive
from ..hierarchy import Hierarchy
from ..hold import Timeouts
from ..layer import Layer
from ..spaces import Grid
from ..variables import Observation, Variable
from .availability import Judgement, Segment, judge, unknown_segments
from .instructions import CoachInstruction, Demonstration, read_instructions
from .modules import SubtaskModule, TaskModule, describe_pattern, learn_layer, task_activation
from .subspaces import SubspaceScore, cells_of, score_subspaces

SelfPractice = Callable[[SubtaskModule, np.random.Generator], Sequence[Demonstration]]
"""Called with a newly created module and the coach's generator; returns the (observation, action) episodes the
learner produced while practising it in its world. Their transitions join the module's model."""


@dataclass(frozen=True)
class CoachConfig:
    """Parameters of the task decomposition; the [ours] choices of DESIGN 3.8 are all here."""

    bins: int = 9
    """Grid cells per variable of every subspace searched, and of every module created (the paper's 9x9)."""
    max_side: int = 3
    """A goal area is a rectangle of at most this many cells along each variable."""
    theta_avail: float = 0.3
    """A module is available where its goal state activation is at least this (and not falling)."""
    window: int = 5
    """Steps ahead over which an available module's g must not fall."""
    fall_tolerance: float = 0.0
    """A drop of g by at most this much does not count as falling."""
    require_rise: bool = True
    """An available module's g must also rise within the window (or reach the goal): a flat g is not moved by
    what the coach does."""
    min_segment: int = 2
    """Unknown runs shorter than this many steps are noise, not subtasks."""
    min_score: float = 0.2
    """A subspace must score at least this to become a subtask; below it the segments stay unknown."""
    gamma: float = 0.9
    """Discount per macro transition of every module the coach creates."""
    hold_timeout: int = 30
    """Reading the instructions, a stay of this many steps in one state counts as a self-transition (`hold.py`)."""
    timeouts: Timeouts = Timeouts(bottom=1, macro=1)
    """How the coach's hierarchy holds actions when it runs (`Hierarchy.timeouts`): one step each, so that it
    decides on every step, as the coach did and as its modules were judged (see the package docstring)."""
    learn_existing: bool = True
    """Existing modules' models also learn a new task's instructions (off-policy) before availability is judged."""
    max_new_modules: int = 6
    """At most this many new subtask modules per task."""
    min_use: float = 0.5
    """A module counts as used by a task (reused, and part of its upper module's pattern) when it is in use in at
    least this share of the task's instructions; a module whose g rises only by accident is in use in few."""

    def __post_init__(self) -> None:
        if self.bins < 2:
            raise ValueError(f"bins must be at least 2, got {self.bins}")
        if not 1 <= self.max_side <= self.bins:
            raise ValueError(f"max_side must lie in [1, bins={self.bins}], got {self.max_side}")
        if not 0.0 < self.theta_avail <= 1.0:
            raise ValueError(f"theta_avail must lie in (0, 1], got {self.theta_avail}")
        if self.window < 0 or self.min_segment < 1 or self.hold_timeout < 1 or self.max_new_modules < 1:
            raise ValueError("window must be >= 0; min_segment, hold_timeout and max_new_modules >= 1")
        if not 0.0 < self.gamma < 1.0:
            raise ValueError(f"gamma must lie in (0, 1), got {self.gamma}")
        if not 0.0 <= self.min_use <= 1.0:
            raise ValueError(f"min_use must lie in [0, 1], got {self.min_use}")


@dataclass(frozen=True)
class DecompositionRound:
    """One pass of steps 1-2d: the unknown segments, every subspace's score, and the module assigned."""

    task: str
    round: int
    segments: tuple[Segment, ...]
    unknown_steps: int
    total_steps: int
    subspaces: tuple[SubspaceScore, ...]
    """Every candidate subspace with its score, best first."""
    chosen: SubspaceScore
    module_id: str
    covered: tuple[int, ...]
    """Indices into `segments` whose end lies in the new module's goal."""
    transitions: int
    """Macro transitions the new module learned from all instructions so far."""
    practice_transitions: int
    reason: str


@dataclass(frozen=True)
class Reuse:
    """A module that existed before the task and serves one of its familiar subtasks."""

    module_id: str
    available_steps: int
    """Steps where it was available before any new module was assigned."""
    active_steps: int
    """Steps where it was the module in use once the decomposition ended."""
    reason: str


@dataclass(frozen=True)
class TaskModuleRecord:
    """Step 6: the module that stands for the task, and the sequence of subtask modules it was built on."""

    task: str
    module_id: str
    uses: tuple[str, ...]
    sequences: tuple[tuple[str, ...], ...]
    """Per instruction, the modules in use in order (runs merged; steps with none skipped)."""
    goal: tuple[str, ...]
    """The goal patterns, described."""
    transitions: int
    reason: str


@dataclass
class TaskReport:
    """Every decision the coach decomposition took for one task."""

    task: str
    instructions: int
    steps: int
    learned_existing: dict[str, int]
    """Macro transitions each existing module learned from this task's instructions."""
    rounds: list[DecompositionRound]
    reused: list[Reuse]
    created: list[str]
    uncovered: list[Segment]
    """Unknown segments left when the loop stopped (empty when every segment is covered)."""
    stopped: str
    task_module: TaskModuleRecord

    def lines(self) -> list[str]:
        """The report as sentences, like the growth log of S3."""
        out = [f"task {self.task!r}: {self.instructions} instructions, {self.steps} steps"]
        out += [f"  {m} learned {n} macro transitions from them" for m, n in self.learned_existing.items()]
        for r in self.rounds:
            ends = sum(s.task_goal for s in r.segments)
            out.append(
                f"  round {r.round}: {len(r.segments)} unknown segments ({r.unknown_steps} of {r.total_steps} steps);"
                f" {len(r.segments)} subgoal candidates, {ends} of them the task goal"
            )
            out += [
                f"    subspace {' x '.join(s.variables)}: score {s.score:.3f}"
                f" (gathering {s.gathering:.3f}, background {s.background:.3f}) at {s.describe()}"
                for s in r.subspaces
            ]
            out.append(f"    {r.reason}")
        out += [f"  {u.reason}" for u in self.reused]
        out.append(f"  stopped: {self.stopped}")
        out.append(f"  {self.task_module.reason}")
        return out


@dataclass
class Coach:
    """Task decomposition from a coach's instructions (S6): subtask modules on two-variable subspaces, reused
    across tasks, and one task module per task over the pattern of the subtask modules it uses."""

    variables: Sequence[Variable]
    actions: Primitive
    config: CoachConfig = field(default_factory=CoachConfig)
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    modules: list[SubtaskModule] = field(default_factory=list)
    """Subtask modules, given ones first; the coach appends the ones it creates."""
    practice: SelfPractice | None = None
    tasks: dict[str, TaskModule] = field(default_factory=dict)
    reports: list[TaskReport] = field(default_factory=list)
    hierarchy: Hierarchy = field(init=False)
    """Every subtask layer (level 1, given ones first) and every task layer (level 2), in order of creation."""

    def __post_init__(self) -> None:
        self.variables = tuple(self.variables)
        if len(self.variables) < 2:
            raise ValueError(f"the coach needs at least two observation variables, got {len(self.variables)}")
        names = [v.name for v in self.variables]
        if len(set(names)) != len(names):
            raise ValueError(f"observation variable names must be unique, got {names}")
        ids = set()
        for m in self.modules:
            if not isinstance(m, SubtaskModule):
                raise TypeError(f"existing modules must be SubtaskModule, got {type(m).__name__}")
            for v in m.variables:
                if v not in names:
                    raise ValueError(f"module {m.id} reads unknown variable {v!r}; the declared variables are {names}")
            if m.layer.actions.n != self.actions.n:
                raise ValueError(f"module {m.id} has {m.layer.actions.n} actions, the coach's {self.actions.n}")
            if m.id in ids:
                raise ValueError(f"module id {m.id!r} appears twice")
            ids.add(m.id)
        self.modules = list(self.modules)
        self.instructions: list[CoachInstruction] = []
        self.hierarchy = Hierarchy([], timeouts=self.config.timeouts)
        for m in self.modules:
            if all(la is not m.layer for la in self.hierarchy.layers):
                self.hierarchy.add(m.layer)

    def instruct(self, task: str, demonstrations: Sequence[Demonstration]) -> TaskReport:
        """Decompose one task from the coach's demonstrations; returns the report of every decision."""
        if task in self.tasks:
            raise ValueError(f"task {task!r} was already instructed; give a new task a new name")
        instrs = read_instructions(task, demonstrations, self.variables, self.actions)
        cfg = self.config
        learned = {}
        if cfg.learn_existing:
            learned = {m.id: m.learn(instrs, cfg.hold_timeout) for m in self.modules}
        self.instructions += instrs
        existing = list(self.modules)
        total = sum(i.length for i in instrs)
        first = [self._judge(i) for i in instrs]
        rounds: list[DecompositionRound] = []
        created: list[str] = []
        judgements = first
        while True:
            segments = unknown_segments(judgements, cfg.min_segment)
            if not segments:
                stopped = "every segment of the instructions is covered by an available module"
                break
            if len(created) >= cfg.max_new_modules:
                stopped = f"max_new_modules={cfg.max_new_modules} reached with {len(segments)} segments unknown"
                break
            ends = np.stack([instrs[s.instruction].values[s.end] for s in segments])
            steps = np.concatenate([instrs[s.instruction].values[s.start : s.end + 1] for s in segments])
            scores = score_subspaces(ends, steps, self.variables, cfg.bins, cfg.max_side)
            best = scores[0]
            if best.score < cfg.min_score:
                stopped = (
                    f"the best subspace {' x '.join(best.variables)} scores {best.score:.3f} < min_score "
                    f"{cfg.min_score}; {len(segments)} segments stay unknown"
                )
                break
            module, n_demo, n_practice = self._create(best, task)
            covered = self._covered(module, segments, instrs)
            created.append(module.id)
            unknown = sum(s.length for s in segments)
            rounds.append(
                DecompositionRound(
                    task,
                    len(rounds) + 1,
                    tuple(segments),
                    unknown,
                    total,
                    tuple(scores),
                    best,
                    module.id,
                    covered,
                    n_demo,
                    n_practice,
                    f"module {module.id} created on {' x '.join(best.variables)} with goal {best.describe()} "
                    f"({len(best.goal_cells)} cells) for {len(covered)} of {len(segments)} segments whose ends lie "
                    f"there: no existing module was available along them; learned {n_demo} macro transitions "
                    f"from {len(self.instructions)} instructions and {n_practice} from self-practice",
                )
            )
            judgements = [self._judge(i) for i in instrs]
        used, sequences = self._used(judgements)
        reused = self._reused(existing, used, first, judgements, total)
        record = self._task_module(task, instrs, judgements, used, sequences)
        report = TaskReport(
            task,
            len(instrs),
            total,
            learned,
            rounds,
            reused,
            created,
            unknown_segments(judgements, cfg.min_segment),
            stopped,
            record,
        )
        self.reports.append(report)
        return report

    def module(self, module_id: str) -> SubtaskModule:
        """The subtask module with this id."""
        for m in self.modules:
            if m.id == module_id:
                return m
        raise KeyError(f"no subtask module {module_id!r}; the coach has {[m.id for m in self.modules]}")

    def _judge(self, instr: CoachInstruction) -> Judgement:
        cfg = self.config
        return judge(instr, self.modules, cfg.theta_avail, cfg.window, cfg.fall_tolerance, rise=cfg.require_rise)

    def _create(self, best: SubspaceScore, task: str) -> tuple[SubtaskModule, int, int]:
        """Step 2d: a module on the chosen subspace with the chosen area as its goal, learned and planned."""
        cfg = self.config
        by_name = {v.name: v for v in self.variables}
        grid = Grid([by_name[n] for n in best.variables], cfg.bins, name=" x ".join(best.variables))
        taken = {la.id for la in self.hierarchy.layers}
        k = len(self.modules) + 1
        while f"C{k}" in taken:
            k += 1
        layer = Layer(f"C{k}", 1, grid, self.actions, gamma=cfg.gamma)
        goal = frozenset(a * cfg.bins + b for a, b in best.goal_cells)
        module = SubtaskModule(layer, layer.add_module(goal), task)
        n_demo = module.learn(self.instructions, cfg.hold_timeout)
        n_practice = 0
        if self.practice is not None:
            episodes = read_instructions(task, self.practice(module, self.rng), self.variables, self.actions)
            n_practice = module.learn(episodes, cfg.hold_timeout)
        self.modules.append(module)
        self.hierarchy.add(layer)
        return module, n_demo, n_practice

    def _covered(
        self, module: SubtaskModule, segments: Sequence[Segment], instrs: Sequence[CoachInstruction]
    ) -> tuple[int, ...]:
        names = [v.name for v in self.variables]
        i, j = (names.index(n) for n in module.variables)
        vi, vj = self.variables[i], self.variables[j]
        out = []
        for k, s in enumerate(segments):
            row = instrs[s.instruction].values[s.end]
            a = int(cells_of(row[i : i + 1], vi, self.config.bins)[0])
            b = int(cells_of(row[j : j + 1], vj, self.config.bins)[0])
            if a >= 0 and b >= 0 and module.module.reached(a * self.config.bins + b):
                out.append(k)
        return tuple(out)

    def _used(self, judgements: Sequence[Judgement]) -> tuple[list[int], list[tuple[str, ...]]]:
        """The modules the task uses, in order of first use, and per instruction the sequence of modules in use."""
        order: list[int] = []
        share: dict[int, int] = {}
        sequences = []
        for j in judgements:
            seq: list[int] = []
            for a in j.active:
                if a >= 0 and (not seq or seq[-1] != a):
                    seq.append(int(a))
            sequences.append(tuple(self.modules[a].id for a in seq))
            for a in dict.fromkeys(seq):
                share[a] = share.get(a, 0) + 1
                if a not in order:
                    order.append(a)
        need = self.config.min_use * len(judgements)
        used = [a for a in order if share[a] >= need]
        if not used and order:
            used = [max(order, key=lambda a: (share[a], -order.index(a)))]
        return used, sequences

    def _reused(
        self,
        existing: Sequence[SubtaskModule],
        used: Sequence[int],
        first: Sequence[Judgement],
        last: Sequence[Judgement],
        total: int,
    ) -> list[Reuse]:
        out = []
        for k, m in enumerate(existing):
            if k not in used:
                continue
            avail = sum(int(j.available[:, k].sum()) for j in first)
            active = sum(int((j.active == k).sum()) for j in last)
            out.append(
                Reuse(
                    m.id,
                    avail,
                    active,
                    f"module {m.id} reused for a familiar subtask: available on {avail} of {total} steps before any "
                    f"new module (g >= {self.config.theta_avail} and not falling), in use on {active}",
                )
            )
        return out

    def _task_module(
        self,
        task: str,
        instrs: Sequence[CoachInstruction],
        judgements: Sequence[Judgement],
        order: Sequence[int],
        sequences: Sequence[tuple[str, ...]],
    ) -> TaskModuleRecord:
        """Step 6: the task's upper module over the pattern of the subtask modules it uses."""
        if not order:
            return TaskModuleRecord(
                task, "", (), tuple(sequences), (), 0,
                f"task {task!r}: no module is in use anywhere along its instructions, so it gets no task module",
            )  # fmt: skip
        uses = tuple(self.modules[a] for a in order)
        ids = tuple(m.id for m in uses)
        if len(uses) == 1:
            self.tasks[task] = TaskModule(task, uses)
            return TaskModuleRecord(
                task, ids[0], ids, tuple(sequences), (), 0,
                f"task {task!r} uses the single module {ids[0]}, which stands for it: no upper module",
            )  # fmt: skip
        cfg = self.config
        space = task_activation(uses, cfg.theta_avail, name=f"pattern for {task}")
        layer_id = f"T{len(self.reports) + 1}"
        while layer_id in {la.id for la in self.hierarchy.layers}:
            layer_id += "_"
        layer = Layer(layer_id, 2, space, Modules(tuple(m.module for m in uses)), gamma=cfg.gamma)
        self.hierarchy.add(layer)
        column = {a: i for i, a in enumerate(order)}

        def states(observations: Sequence[Observation]) -> np.ndarray:
            """The task layer's pattern state of each observation, read through the hierarchy."""
            return np.array([self.hierarchy.states(o)[layer.id] for o in observations], dtype=np.int64)

        def local(instr: CoachInstruction) -> np.ndarray:
            """The upper action per step: the module in use; a step with none (its g still below theta) takes the
            next module in use, since the coach is already heading into that subtask [ours]."""
            labels = [column.get(int(a), -1) for a in judgements[instr.index].active]
            for t in range(len(labels) - 2, -1, -1):
                if labels[t] < 0:
                    labels[t] = labels[t + 1]
            return np.array(labels, dtype=np.int64)

        n = 0
        for instr in instrs:
            n += learn_layer(layer, [_relabel(instr, local(instr))], states, cfg.hold_timeout)
        ends = sorted({int(states([i.observations[-1]])[0]) for i in instrs})
        module = layer.add_module(frozenset(ends))
        layer.plan()
        self.hierarchy.touch()
        self.tasks[task] = TaskModule(task, uses, layer, module)
        goal = tuple(describe_pattern(space, s) for s in ends)
        usual = max(dict.fromkeys(sequences), key=lambda s: (sequences.count(s), -len(s)))
        return TaskModuleRecord(
            task,
            module.id,
            ids,
            tuple(sequences),
            goal,
            n,
            f"upper module {module.id} added for task {task!r} on the pattern of {', '.join(ids)}; usual sequence "
            f"{' > '.join(usual)} ({sequences.count(usual)} of {len(sequences)} instructions); goal: "
            + " or ".join(f"[{g}]" for g in goal),
        )


def _relabel(instr: CoachInstruction, actions: np.ndarray) -> CoachInstruction:
    """The instruction with the module in use as its action, for the upper layer's model."""
    return CoachInstruction(instr.task, instr.index, instr.observations, actions, instr.values)


__all__ = ["Coach", "CoachConfig", "DecompositionRound", "Reuse", "TaskModuleRecord", "TaskReport"]
