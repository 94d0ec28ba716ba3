"""The multi-layered learning system of Takahashi & Asada: pure numpy and scipy, no world, no I/O."""

from .actions import Modules, Primitive, wheel_labels
from .construction import AutoConstruction, ConstructionConfig, Progress, assign_modules
from .control import Controller, Explorer, Greedy, Timeouts
from .hierarchy import Hierarchy
from .layer import Layer, WinnerSpace
from .model import TransitionModel
from .module import LearningModule
from .planning import Plan, value_iteration
from .spaces import LOST, Grid, StateSpace, Union
from .task import TaskRunner, targets_of
from .trace import Trace, TraceStep
from .variables import Observation, Variable

__all__ = [
    "LOST",
    "AutoConstruction",
    "ConstructionConfig",
    "Controller",
    "Explorer",
    "Greedy",
    "Grid",
    "Hierarchy",
    "Layer",
    "LearningModule",
    "Modules",
    "Observation",
    "Plan",
    "Primitive",
    "Progress",
    "StateSpace",
    "TaskRunner",
    "Timeouts",
    "Trace",
    "TraceStep",
    "TransitionModel",
    "Union",
    "Variable",
    "WinnerSpace",
    "assign_modules",
    "targets_of",
    "value_iteration",
    "wheel_labels",
]
