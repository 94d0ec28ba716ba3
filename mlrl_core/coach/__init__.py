"""Task decomposition from a coach's instructions (S6, Takahashi, Hikita & Asada 2003).

A coach shows example behaviours of a task. The learner finds where its learning modules are available along
them, treats the rest as unknown subtasks, gives each a learning module on the two-variable subspace where the
subtask's subgoal candidates gather most compactly, reuses modules for familiar subtasks, and adds one upper
module per task on the pattern of the goal state activations of the modules the task uses.

    coach = Coach(variables, actions, CoachConfig(), np.random.default_rng(seed))
    report = coach.instruct("chase", demonstrations)   # [(observation, action), ...] per demonstration
    print("\\n".join(report.lines()))
    runner = TaskRunner(coach.hierarchy, target, None, rng, top=coach.tasks["chase"].top)  # its own timeouts

`coach.hierarchy` is an ordinary `Hierarchy`: every subtask layer at level 1, every task layer at level 2, so
`recipe_of` describes it and `persistence.save` stores it, its timeouts included.

It runs deciding on every step (`CoachConfig.timeouts`), not with the held macro actions of S3: the coach gave a
command on every step, its modules were judged available step by step, and its task layers learned which module
is in use at each step. Holding would also undo a subtask whose end is finer than its module's grid. A goal cell
of a 9 x 9 grid spans several positions, so the task layer hands over to the next module before the coach's end
point is reached, e.g. one step off the landmark whose visit reveals the next one. Where that module cannot yet
place the observation it wanders. A wandering command held for up to `Timeouts.bottom` steps runs out of the cell
or stands still, and a task layer that re-decides only on progress does not call the first module back. Deciding
on every step makes the wander a random walk around the cell, which finds the point (tests/core/test_coach.py).

- `instructions.py`: checking demonstrations; macro transitions from them;
- `availability.py`: steps 1-2, available modules and unknown segments;
- `subspaces.py`: step 3, the compactness score of every two-variable subspace;
- `modules.py`: the subtask module, the task pattern activation and the task module;
- `decomposition.py`: the loop, steps 4-6, and the report of every decision.
"""

from .availability import Judgement, Segment, available, judge, unknown_segments
from .decomposition import (
    Coach,
    CoachConfig,
    DecompositionRound,
    Reuse,
    SelfPractice,
    TaskModuleRecord,
    TaskReport,
)
from .instructions import CoachInstruction, Demonstration, macro_transitions, read_instructions
from .modules import LEVELS, SubtaskModule, TaskModule, describe_pattern, task_activation
from .subspaces import SubspaceScore, cells_of, score_subspaces

__all__ = [
    "LEVELS",
    "Coach",
    "CoachConfig",
    "CoachInstruction",
    "DecompositionRound",
    "Demonstration",
    "Judgement",
    "Reuse",
    "Segment",
    "SelfPractice",
    "SubspaceScore",
    "SubtaskModule",
    "TaskModule",
    "TaskModuleRecord",
    "TaskReport",
    "available",
    "cells_of",
    "describe_pattern",
    "judge",
    "macro_transitions",
    "read_instructions",
    "score_subspaces",
    "task_activation",
    "unknown_segments",
]
