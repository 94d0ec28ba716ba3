"""The hierarchy: levels from the bottom (sensors and motors) to the top, where one module stands for the task.

A level is a rank and may hold several layers (S4). Goal state activations flow up: bottom layers read the
observation, each higher layer's state is an Activation of the modules below. Behaviour activation flows down
(see `control.py`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .actions import Modules, Primitive, groups_of
from .activation import Activation
from .hold import Timeouts
from .layer import Layer
from .learners import LearnerOptions, make_learner
from .spaces import LOST
from .variables import Observation


class Hierarchy:
    """Layers grouped into levels, bottom first."""

    def __init__(self, bottom: Layer | list[Layer], *, timeouts: Timeouts | None = None) -> None:
        self.timeouts = timeouts
        """How long its layers hold their actions when a `TaskRunner` is given no timeouts (`hold.py`); None: the
        controller's defaults, `Timeouts()`. S3's construction sets the holds it explored with; the coach's
        hierarchy decides on every step (S6)."""
        self.layers: list[Layer] = []
        """Every layer, in an order where each comes after the layers it reads (bottom first)."""
        self._by_id: dict[str, Layer] = {}
        self._readers: list[tuple[str, Callable[[Any], int], bool]] = []
        """Per layer, bottom first: its id, its space's `index` and whether it reads the states below (it runs on
        every control step)."""
        self.version = 0
        """Bumped whenever the structure changes, so viewers know to redraw the layer graph."""
        for layer in bottom if isinstance(bottom, list) else [bottom]:
            self.add(layer)

    def add(self, layer: Layer) -> Layer:
        """Add a layer above the layers it reads."""
        if layer.id in self._by_id:
            raise ValueError(f"layer id {layer.id!r} is taken")
        if isinstance(layer.space, Activation):
            for src in layer.space.sources:
                if src.id not in self._by_id or src.level >= layer.level:
                    raise ValueError(f"layer {layer.id} reads {src.id}, which is not a lower layer of this hierarchy")
        elif layer.level != 1:
            raise ValueError(f"layer {layer.id} reads observations, so it belongs to level 1")
        self.layers.append(layer)
        self._by_id[layer.id] = layer
        self._readers.append((layer.id, layer.space.index, isinstance(layer.space, Activation)))
        self.touch()
        return layer

    def layer(self, layer_id: str) -> Layer:
        """The layer with this id."""
        try:
            return self._by_id[layer_id]
        except KeyError:
            raise KeyError(f"no layer {layer_id!r}; the hierarchy has {list(self._by_id)}") from None

    @property
    def levels(self) -> list[list[Layer]]:
        """The layers of each level, bottom level first."""
        top = max(layer.level for layer in self.layers)
        return [[la for la in self.layers if la.level == k] for k in range(1, top + 1)]

    @property
    def bottom(self) -> Layer:
        return self.layers[0]

    @property
    def top(self) -> Layer:
        """The last layer added: in a finished hierarchy, the one that stands for the task."""
        return self.layers[-1]

    def stack(self, gamma: float, learner: str | LearnerOptions = "model_based") -> Layer:
        """S3: add a layer on the winner of the current top layer, acting by activating its modules."""
        lower = self.top
        layer = Layer(
            f"L{lower.level + 1}",
            lower.level + 1,
            Activation([lower], "winner"),
            Modules(tuple(lower.modules)),
            gamma=gamma,
            learner=make_learner(learner),
        )
        return self.add(layer)

    def touch(self) -> None:
        """Note a change of structure (a module or layer was added)."""
        self.version += 1

    def states(self, obs: Observation) -> dict[str, int]:
        """The state of every layer, by layer id."""
        out: dict[str, int] = {}
        for layer_id, index, upper in self._readers:
            out[layer_id] = index(out) if upper else index(obs)
        return out

    def activations(self, states: dict[str, int]) -> dict[str, float]:
        """Goal state activation g of every module in the given layer states."""
        g: dict[str, float] = {}
        for layer in self.layers:
            if layer.n_modules == 0:
                continue
            s = states.get(layer.id, LOST)
            row = layer.values[s] if s != LOST else np.zeros(layer.n_modules)
            g.update({m.id: round(float(v), 4) for m, v in zip(layer.modules, row, strict=True)})
        return g

    def structure(self) -> dict[str, Any]:
        """Levels, layers, modules and the edges from each upper module to the lower modules it can activate."""
        levels = []
        edges = []
        for k, layers in enumerate(self.levels, start=1):
            described = []
            for layer in layers:
                modules = [
                    {
                        "id": m.id,
                        "name": m.name,
                        "layer": layer.id,
                        "goal": m.goal_description,
                        "n_states": layer.n_states,
                    }
                    for m in layer.modules
                ]
                described.append(
                    {
                        "id": layer.id,
                        "level": k,
                        "state_space": layer.space.name,
                        "n_states": layer.n_states,
                        "action_space": layer.actions.name,
                        "learner": layer.learner.options.kind,
                        "modules": modules,
                    }
                )
                edges += [{"from": m.id, "to": low} for m in layer.modules for low in activated_ids(layer)]
            levels.append({"level": k, "layers": described})
        return {"levels": levels, "edges": edges, "version": self.version}

    def snapshot(self, states: dict[str, int], chain: list[str]) -> dict[str, Any]:
        """Everything a viewer needs of this instant: activations, active chain, layer states and the structure."""
        return {
            "g": self.activations(states),
            "chain": list(chain),
            "states": self.describe_states(states),
            "structure": self.structure(),
        }

    def describe_states(self, states: dict[str, int]) -> dict[str, str]:
        """Every layer's state in words."""
        return {la.id: la.describe(s) if (s := states.get(la.id, LOST)) != LOST else "not placed" for la in self.layers}


def activated_ids(layer: Layer) -> list[str]:
    """Ids of the lower modules that `layer`'s actions can activate."""
    return [m.id for g in groups_of(layer.actions) if not isinstance(g, Primitive) for m in g.modules]
