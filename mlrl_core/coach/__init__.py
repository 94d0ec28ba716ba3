"""Task decomposition from a coach's instructions (S6, Takahashi, Hikita & Asada 2003).

A coach shows example behaviours of a task. The learner finds where its learning modules are available along
them, treats the rest as unknown subtasks, gives each a learning module on the two-variable subspace where the
subtask's subgoal candidates gather most compactly, reuses modules for familiar subtasks, and adds one upper
module per task on the pattern of the goal state activations of the modules the task uses.

    coach = Coach(variables, actions, CoachConfig(), np.random.default_rng(seed))
    report = coach.instruct("chase", demonstrations)   # [(observation, action), ...] per demonstration
    print("\\n".join(report.lines()))

- `instructions.py`: checking demonstrations; macro transitions from them;
- `availability.py`: steps 1-2, available modules and unknown segments;
- `subspaces.py`: step 3, the compactness score of every two-variable subspace;
- `modules.py`: the subtask module, the task pattern space and the task module;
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
from .modules import LEVELS, SubtaskModule, TaskModule, TaskPattern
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
    "TaskPattern",
    "TaskReport",
    "available",
    "cells_of",
    "judge",
    "macro_transitions",
    "read_instructions",
    "score_subspaces",
    "unknown_segments",
]
