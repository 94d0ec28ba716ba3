"""The multi-layered learning system of Takahashi & Asada: pure numpy and scipy, no world, no I/O but save/load."""

from .actions import ActionSpace, Modules, Parallel, Primitive, wheel_labels
from .activation import Activation
from .construction import AutoConstruction, ConstructionConfig, Progress, assign_modules
from .control import Commands, Controller, Explorer, Greedy
from .hierarchy import Hierarchy
from .hold import MacroHold, Timeouts
from .layer import Layer
from .learners import LearnerOptions, ModelBased, ModelBasedOptions, QLearning, QLearningOptions, make_learner
from .model import TransitionModel
from .module import LearningModule
from .persistence import CheckpointError, load, save
from .planning import Plan, value_iteration
from .recipe import HierarchyRecipe
from .recipe_build import auto_construction, build, recipe_of
from .spaces import LOST, Grid, Product, StateSpace, Union
from .task import TaskRunner, targets_of, task_path
from .trace import Trace, TraceStep
from .variables import Observation, Variable

__all__ = [
    "LOST",
    "CheckpointError",
    "HierarchyRecipe",
    "ActionSpace",
    "Activation",
    "AutoConstruction",
    "Commands",
    "ConstructionConfig",
    "Controller",
    "Explorer",
    "Greedy",
    "Grid",
    "Hierarchy",
    "Layer",
    "LearnerOptions",
    "LearningModule",
    "MacroHold",
    "ModelBased",
    "ModelBasedOptions",
    "Modules",
    "Observation",
    "Parallel",
    "Plan",
    "Primitive",
    "Product",
    "Progress",
    "QLearning",
    "QLearningOptions",
    "StateSpace",
    "TaskRunner",
    "Timeouts",
    "Trace",
    "TraceStep",
    "TransitionModel",
    "Union",
    "Variable",
    "assign_modules",
    "build",
    "auto_construction",
    "load",
    "recipe_of",
    "save",
    "make_learner",
    "targets_of",
    "task_path",
    "value_iteration",
    "wheel_labels",
]
