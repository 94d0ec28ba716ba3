"""The hierarchy: layers from the bottom (sensors and motors) to the top, where one module stands for the task.

Goal state activations flow up: the bottom layer's state comes from the observation, each higher layer's state
is the winner among the modules below. Behaviour activation flows down (see `control.py`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .actions import Modules
from .layer import Layer, WinnerSpace
from .spaces import LOST
from .variables import Observation


class Hierarchy:
    """Layers stacked one per level, bottom first (S3)."""

    def __init__(self, bottom: Layer) -> None:
        self.layers: list[Layer] = [bottom]
        self.version = 0
        """Bumped whenever the structure changes, so viewers know to redraw the layer graph."""

    @property
    def bottom(self) -> Layer:
        return self.layers[0]

    @property
    def top(self) -> Layer:
        return self.layers[-1]

    def stack(self, gamma: float) -> Layer:
        """Add a layer whose state is the winner of the current top layer and whose actions activate its modules."""
        lower = self.top
        layer = Layer(
            f"L{lower.level + 1}",
            lower.level + 1,
            WinnerSpace(lower),
            Modules(tuple(m.id for m in lower.modules)),
            gamma=gamma,
        )
        self.layers.append(layer)
        self.touch()
        return layer

    def touch(self) -> None:
        """Note a change of structure (a module or layer was added)."""
        self.version += 1

    def states(self, obs: Observation) -> list[int]:
        """The state of every layer, bottom first; above an unplaceable observation every layer reads 'none'."""
        s = self.bottom.state_of(obs)
        out = [s]
        for lower, upper in zip(self.layers, self.layers[1:], strict=False):
            assert isinstance(upper.space, WinnerSpace)
            s = upper.space.none if s == LOST else int(lower.winner[s])
            out.append(s)
        return out

    def activations(self, states: list[int]) -> dict[str, float]:
        """Goal state activation g of every module in the given layer states."""
        g: dict[str, float] = {}
        for layer, s in zip(self.layers, states, strict=False):
            if layer.n_modules == 0:
                continue
            row = layer.values[s] if s != LOST else np.zeros(layer.n_modules)
            g.update({m.id: round(float(v), 4) for m, v in zip(layer.modules, row, strict=True)})
        return g

    def structure(self) -> dict[str, Any]:
        """Levels, layers, modules and the edges from each upper module to the lower modules it can activate."""
        levels = []
        edges = []
        for layer in self.layers:
            modules = [
                {"id": m.id, "name": m.name, "layer": layer.id, "goal": m.goal_description, "n_states": layer.n_states}
                for m in layer.modules
            ]
            levels.append(
                {
                    "level": layer.level,
                    "layers": [
                        {
                            "id": layer.id,
                            "level": layer.level,
                            "state_space": layer.space.name,
                            "n_states": layer.n_states,
                            "action_space": describe_actions(layer),
                            "modules": modules,
                        }
                    ],
                }
            )
            if isinstance(layer.actions, Modules):
                edges += [{"from": m.id, "to": low} for m in layer.modules for low in layer.actions.module_ids]
        return {"levels": levels, "edges": edges, "version": self.version}


def describe_actions(layer: Layer) -> str:
    """The layer's action space in a few words."""
    if isinstance(layer.actions, Modules):
        return f"activate one of {layer.actions.n} modules of L{layer.level - 1}"
    return f"{layer.actions.actuator} ({layer.actions.n})"
