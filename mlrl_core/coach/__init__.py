"""Task decomposition from a coach's instructions (S6, Takahashi, Hikita & Asada 2003).

A coach shows example behaviours of a task. The learner finds where its learning modules are available along
them, treats the rest as unknown subtasks, gives each a learning module on the two-variable subspace where the
subtask's subgoal candidates gather most compactly, reuses modules for familiar subtasks, and adds one upper
module per task on the pattern of the goal state activations of the modules the task uses.

    coach = Coach(variables, actions, CoachConfig(), np.random.default_rng(seed))
    report = coach.instruct("chase", demonstrations)   # [(observation, action), ...] per demonstration
    print("\\n".join(report.lines()))
    runner = TaskRunner(coach.hierarchy, target, Timeouts(bottom=0, macro=0), rng, top=coach.tasks["chase"].top)

`coach.hierarchy` is an ordinary `Hierarchy`: every subtask layer at level 1, every task layer at level 2, so
`recipe_of` describes it and `persistence.save` stores it. Timeouts of 0 re-decide every step, as the modules were
judged along the instructions; held macro actions stall where a subtask layer cannot place the observation.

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
