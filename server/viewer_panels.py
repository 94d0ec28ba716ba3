"""The viewer's GUI panel: learning progress and controls, activation bars, the layer graph, the robot's cameras.

Widgets only show what the latest snapshot says and forward button presses as commands; which command is legal
is the Lab's business. Each setter skips unchanged values because every assignment is a websocket message.
"""

from __future__ import annotations

import html
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import viser

from server.viewer_graph import activation_bars_html, layer_graph_html

Command = tuple[str, str]
CommandHandler = Callable[[Command], None]

CAMERA_SHAPES = {"perspective": (240, 320, 3), "omni": (240, 240, 3)}
"""Each camera image the panel shows, to the size of its placeholder (the rendered size)."""
_CAMERA_TITLES = {"perspective": "Robot's perspective camera", "omni": "Robot's omni camera"}

# The learning button's label and the command it sends, by phase. The names are the REST learning commands.
_LEARNING_BUTTON = {
    "learning": ("Pause learning", "pause", viser.Icon.PLAYER_PAUSE),
    "paused": ("Resume learning", "resume", viser.Icon.PLAYER_PLAY),
    "ready": ("Learning complete", "", viser.Icon.CHECK),
    "running_task": ("Learning complete", "", viser.Icon.CHECK),  # tasks run on a learned hierarchy
}
_LEARNING_DEFAULT = ("Start learning", "start", viser.Icon.PLAYER_PLAY)
_PHASE_COLORS = {
    "learning": "#2563eb",
    "paused": "#d97706",
    "ready": "#16a34a",
    "running_task": "#7c3aed",
    "crashed": "#dc2626",
}


def _fmt_int(value: Any) -> str:
    try:
        return f"{int(value):,}"
    except (TypeError, ValueError):
        return "–"


def progress_html(phase: str, learning: Mapping[str, Any]) -> str:
    """The phase badge and the learning counters in one small block."""
    color = _PHASE_COLORS.get(phase, "#6b7280")
    rate = learning.get("steps_per_s")
    rate_text = f"{float(rate):,.0f}" if isinstance(rate, int | float) else "–"
    level = learning.get("level")
    return (
        '<div style="font-size:12px;line-height:1.5">'
        f'<span data-phase="{phase}" style="background:{color};color:white;border-radius:9px;padding:1px 8px;'
        f'font-weight:600">{phase.replace("_", " ")}</span>'
        f'<span style="margin-left:8px">steps <b>{_fmt_int(learning.get("steps_done"))}</b> / '
        f"{_fmt_int(learning.get('steps_total'))}</span>"
        f'<span style="margin-left:8px"><b>{rate_text}</b> steps/s</span>'
        + (f'<span style="margin-left:8px">level {_fmt_int(level)}</span>' if level is not None else "")
        + "</div>"
    )


class ViewerPanels:
    """Builds the GUI once and updates its widgets in place."""

    def __init__(self, gui: viser.GuiApi, send: CommandHandler) -> None:
        self._send = send
        self._last: dict[str, Any] = {}
        self._learning_command = _LEARNING_DEFAULT[1]

        with gui.add_folder("Learning", order=0):
            self.progress_bar = gui.add_progress_bar(0.0, color="blue")
            self.progress = gui.add_html(progress_html("idle", {}))
            self.learning_button = gui.add_button(_LEARNING_DEFAULT[0], icon=_LEARNING_DEFAULT[2], color="indigo")
            self.task_choice = gui.add_dropdown("Task", options=("(no scenario yet)",), disabled=True)
            self.task_button = gui.add_button(
                "Run the task",
                icon=viser.Icon.TARGET_ARROW,
                color="teal",
                hint="Run the chosen task once, in real time",
            )
            self.message = gui.add_html("")
        # The hierarchy first, right under the controls: how it forms is what the lab is for.
        with gui.add_folder("Goal state activation", order=1):
            self.bars = gui.add_html(activation_bars_html(None, None))
        with gui.add_folder("Layer graph", order=2):
            self.graph = gui.add_html(layer_graph_html(None, None))
        self.cameras: dict[str, viser.GuiImageHandle] = {}
        for order, (name, shape) in enumerate(CAMERA_SHAPES.items(), start=3):
            with gui.add_folder(_CAMERA_TITLES[name], order=order):
                placeholder = np.zeros(shape, dtype=np.uint8)
                self.cameras[name] = gui.add_image(placeholder, format="jpeg", jpeg_quality=80)

        self.learning_button.on_click(lambda _: self._press(("learning", self._learning_command)))
        self._tasks: dict[str, str] = {}
        """Task titles shown in the dropdown, to the task names of the loaded scenario."""
        self.task_button.on_click(lambda _: self._run_chosen_task())

    def _run_chosen_task(self) -> None:
        task = self._tasks.get(self.task_choice.value)
        if task is None:
            self.show_message("no task to run: the scenario is not loaded yet", error=True)
        else:
            self._press(("task", task))

    def show_tasks(self, tasks: Mapping[str, str]) -> None:
        """Offer the loaded scenario's tasks, given as name -> title (when they changed)."""
        by_title = {title: name for name, title in tasks.items()}
        if by_title == self._tasks:
            return
        self._tasks = by_title
        titles = tuple(self._tasks) or ("(no tasks)",)
        self.task_choice.options = titles
        self.task_choice.value = titles[0]
        self.task_choice.disabled = not self._tasks

    def _press(self, command: Command) -> None:
        try:
            self._send(command)
        except Exception as exc:  # the Lab refused: tell the person why instead of failing silently
            self.show_message(f"{command[0]} {command[1]}: {exc}", error=True)
        else:
            self.show_message(f"sent {command[0]} {command[1]}")

    def show_message(self, text: str, *, error: bool = False) -> None:
        """A one-line note under the buttons, red for a refusal."""
        color = "#dc2626" if error else "#6b7280"
        self._set(self.message, "content", f'<div style="font-size:11px;color:{color}">{html.escape(text)}</div>')

    def _set(self, handle: Any, attr: str, value: Any) -> None:
        key = f"{id(handle)}.{attr}"
        if self._last.get(key) != value:
            self._last[key] = value
            setattr(handle, attr, value)

    def show_progress(self, phase: str, learning: Mapping[str, Any]) -> None:
        """Phase, counters, and the learning button's label for this phase."""
        self._set(self.progress, "content", progress_html(phase, learning))
        done, total = learning.get("steps_done") or 0, learning.get("steps_total") or 0
        self._set(self.progress_bar, "value", round(100.0 * done / total, 1) if total else 0.0)
        label, command, icon = _LEARNING_BUTTON.get(phase, _LEARNING_DEFAULT)
        self._learning_command = command
        self._set(self.learning_button, "label", label)
        self._set(self.learning_button, "icon", icon)
        busy = phase in ("running_task", "crashed")
        self._set(self.learning_button, "disabled", busy or not command)
        self._set(self.task_button, "disabled", phase != "ready")  # tasks run on a built hierarchy

    def show_hierarchy(self, structure: Mapping[str, Any] | None, activations: Mapping[str, Any] | None) -> None:
        """Redraw the bars and the graph from the structure and the latest activations."""
        self._set(self.bars, "content", activation_bars_html(structure, activations))
        self._set(self.graph, "content", layer_graph_html(structure, activations))

    def show_image(self, camera: str, image: np.ndarray) -> bool:
        """Replace `camera`'s picture (never skipped: a new frame is always news); False if it has no panel."""
        handle = self.cameras.get(camera)
        if handle is None:
            return False
        handle.image = image
        return True
