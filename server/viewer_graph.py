"""HTML for the viewer's goal-activation bars and live layer graph.

Pure functions from the hierarchy structure and the latest activations to HTML strings, so they can be tested
without a server and the viewer only has to push the result. A module's colour is its goal state activation `g`
(S3: the normalised state value, 1 at its goal); the active chain is the path of behaviour activation from the
top module down to the module driving the motors.
"""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

# Viridis stops: perceptually even and readable on the light panel, so a bar's shade reads as its value.
_STOPS = (
    (0.0, (68, 1, 84)),
    (0.25, (59, 82, 139)),
    (0.5, (33, 145, 140)),
    (0.75, (94, 201, 98)),
    (1.0, (253, 231, 37)),
)
CHAIN_COLOR = "#f97316"
MAX_PER_ROW = 20  # wrap wide layers so a 40-module bottom layer stays legible in a side panel
_GRAPH_WIDTH = 380


@dataclass(frozen=True)
class LayerView:
    """One layer as drawn: its id, level, a caption and its module ids in order."""

    id: str
    level: int
    caption: str
    modules: tuple[str, ...]
    goals: Mapping[str, str]


def _finite(value: Any) -> float | None:
    """`value` as a float in [0, 1], or None when unknown (missing or NaN)."""
    if value is None:
        return None
    value = float(value)
    if value != value:  # NaN: the module has no estimate here
        return None
    return min(max(value, 0.0), 1.0)


def g_color(g: float | None) -> str:
    """The colour of a goal state activation in [0, 1]; unknown (None/NaN) is light grey."""
    g = _finite(g)
    if g is None:
        return "#d1d5db"
    for (g0, c0), (g1, c1) in zip(_STOPS, _STOPS[1:], strict=False):
        if g <= g1:
            t = (g - g0) / (g1 - g0)
            r, gr, b = (round(a + (bb - a) * t) for a, bb in zip(c0, c1, strict=True))
            return f"#{r:02x}{gr:02x}{b:02x}"
    return "#fde725"


def layer_views(structure: Mapping[str, Any] | None, g: Mapping[str, float]) -> list[LayerView]:
    """Layers bottom level first. Without a structure yet, group the activations by their 'L1.m0' id prefix."""
    views: list[LayerView] = []
    if structure and structure.get("levels"):
        for level in structure["levels"]:
            for layer in level.get("layers", []):
                modules = tuple(m["id"] for m in layer.get("modules", []))
                goals = {m["id"]: str(m.get("goal", "")) for m in layer.get("modules", [])}
                caption = f"{layer['id']} · {layer.get('state_space', '')}"
                level_no = int(layer.get("level", level.get("level", 0)))
                views.append(LayerView(layer["id"], level_no, caption, modules, goals))
        return views
    by_layer: dict[str, list[str]] = {}
    for module_id in g:
        by_layer.setdefault(module_id.split(".")[0], []).append(module_id)
    for i, (layer_id, modules) in enumerate(by_layer.items()):
        views.append(LayerView(layer_id, i + 1, layer_id, tuple(modules), {}))
    return views


def _short(module_id: str) -> str:
    return module_id.split(".", 1)[-1]


def _tip(module_id: str, value: float | None, goal: str) -> str:
    """The hover text of a module (id, g, goal), escaped for an attribute."""
    shown = "?" if value is None else f"{value:.2f}"
    return html.escape(f"{module_id}  g={shown}  {goal}")


def _bar(module_id: str, value: float | None, goal: str, active: bool) -> str:
    height = 0.0 if value is None else value * 100
    outline = f"outline:2px solid {CHAIN_COLOR};" if active else ""
    return (
        f'<div title="{_tip(module_id, value, goal)}" data-module="{html.escape(module_id)}" '
        f'style="flex:1 1 0;min-width:3px;max-width:22px;height:100%;display:flex;align-items:flex-end;'
        f'background:#f3f4f6;{outline}">'
        # A known g of 0 keeps a 2 px stub, so "knows nothing yet" reads differently from "no estimate".
        f'<div style="width:100%;height:{height:.0f}%;min-height:{0 if value is None else 2}px;'
        f'background:{g_color(value)}"></div></div>'
    )


def activation_bars_html(structure: Mapping[str, Any] | None, activations: Mapping[str, Any] | None) -> str:
    """One row of vertical goal-activation bars per layer, top level first, the active chain outlined."""
    activations = activations or {}
    g: Mapping[str, float] = activations.get("g") or {}
    chain = set(activations.get("chain") or [])
    views = layer_views(structure, g)
    if not any(v.modules for v in views):
        return (
            '<div class="mlrl-bars" style="font-size:12px;color:#6b7280;padding:4px 2px">'
            "No learning modules yet. The robot is exploring; modules are created when the learning stage "
            "assigns goals (S3).</div>"
        )
    rows = []
    for view in sorted(views, key=lambda v: -v.level):
        bars = "".join(_bar(m, _finite(g.get(m)), view.goals.get(m, ""), m in chain) for m in view.modules)
        rows.append(
            '<div style="margin:2px 0 6px"><div style="font-size:11px;color:#374151;white-space:nowrap;'
            f'overflow:hidden;text-overflow:ellipsis">{html.escape(view.caption)} · {len(view.modules)} modules</div>'
            f'<div style="display:flex;gap:1px;height:38px;align-items:flex-end">{bars}</div></div>'
        )
    legend = (
        '<div style="font-size:10px;color:#6b7280">bar height and colour = goal state activation g (0..1); '
        f'<span style="color:{CHAIN_COLOR};font-weight:600">outlined</span> = behaviour-activated (active chain)</div>'
    )
    return f'<div class="mlrl-bars">{"".join(rows)}{legend}</div>'


Node = tuple[float, float, float]
"""A drawn module: centre x, centre y, radius."""


def _positions(views: Sequence[LayerView]) -> tuple[dict[str, Node], list[tuple[float, str]], float]:
    """Node centres and radii, row captions, and the drawing height: top level at the top, wide layers wrapped."""
    left, right = 34.0, _GRAPH_WIDTH - 8.0
    pos: dict[str, Node] = {}
    captions: list[tuple[float, str]] = []
    y = 14.0
    for view in sorted(views, key=lambda v: -v.level):
        count = max(1, len(view.modules))
        per_row = min(count, MAX_PER_ROW)
        step = (right - left) / per_row
        radius = max(3.0, min(9.0, step * 0.38))
        pitch = 2.4 * radius + 4
        sub_rows = (count + per_row - 1) // per_row
        captions.append((y + (sub_rows - 1) * pitch / 2, view.id))
        for i, module_id in enumerate(view.modules):
            row, col = divmod(i, per_row)
            in_row = min(per_row, count - row * per_row)
            # Centre short rows so a single top module sits above the middle of its layer.
            x0 = left + (right - left - in_row * step) / 2
            pos[module_id] = (x0 + (col + 0.5) * step, y + row * pitch, radius)
        y += sub_rows * pitch + 22
    return pos, captions, y - 8


def _line(a: Node, b: Node, stroke: str, width: float) -> str:
    return (
        f'<line x1="{a[0]:.1f}" y1="{a[1]:.1f}" x2="{b[0]:.1f}" y2="{b[1]:.1f}" '
        f'stroke="{stroke}" stroke-width="{width}"/>'
    )


def _node(module_id: str, node: Node, value: float | None, goal: str, active: bool) -> str:
    x, y, r = node
    ring, width = (CHAIN_COLOR, 3) if active else ("#ffffff", 1)
    out = (
        f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{r:.1f}" fill="{g_color(value)}" stroke="{ring}" '
        f'stroke-width="{width}" data-module="{html.escape(module_id)}">'
        f"<title>{_tip(module_id, value, goal)}</title></circle>"
    )
    if r >= 7:  # room for a name: dark ink on the bright end of the colour map, white on the dark end
        ink = "#111827" if value is not None and value >= 0.45 else "#ffffff"
        out += (
            f'<text x="{x:.1f}" y="{y + 2.5:.1f}" font-size="7" text-anchor="middle" fill="{ink}">'
            f"{html.escape(_short(module_id))}</text>"
        )
    return out


def layer_graph_html(structure: Mapping[str, Any] | None, activations: Mapping[str, Any] | None) -> str:
    """An SVG of the hierarchy: a row per layer (top level at the top), nodes coloured by g, the chain highlighted."""
    activations = activations or {}
    g: Mapping[str, float] = activations.get("g") or {}
    chain: list[str] = list(activations.get("chain") or [])
    views = layer_views(structure, g)
    if not any(v.modules for v in views):
        return '<div style="font-size:12px;color:#6b7280">The layer graph appears once the first modules exist.</div>'
    pos, captions, height = _positions(views)
    parts: list[str] = []
    edges = list((structure or {}).get("edges") or [])
    if len(edges) <= 400:  # beyond that the faint edges are only grey noise
        for edge in edges:
            a, b = pos.get(edge.get("from", "")), pos.get(edge.get("to", ""))
            if a and b:
                parts.append(_line(a, b, "#d1d5db", 0.6))
    for upper, lower in zip(chain, chain[1:], strict=False):
        a, b = pos.get(upper), pos.get(lower)
        if a and b:
            parts.append(_line(a, b, CHAIN_COLOR, 2.5))
    goals = {m: goal for v in views for m, goal in v.goals.items()}
    active = set(chain)
    for module_id, node in pos.items():
        parts.append(_node(module_id, node, _finite(g.get(module_id)), goals.get(module_id, ""), module_id in active))
    for y, label in captions:
        parts.append(
            f'<text x="2" y="{y + 4:.1f}" font-size="11" font-weight="600" fill="#374151">{html.escape(label)}</text>'
        )
    svg = (
        f'<svg class="mlrl-graph" viewBox="0 0 {_GRAPH_WIDTH} {height:.0f}" width="100%" '
        f'xmlns="http://www.w3.org/2000/svg" style="display:block">{"".join(parts)}</svg>'
    )
    return svg + _chain_caption(chain, activations.get("states") or {})


def _chain_caption(chain: Sequence[str], states: Mapping[str, Any]) -> str:
    """Say in words which modules are active and what each layer currently perceives."""
    if chain:
        text = " → ".join(html.escape(m) for m in chain)
        line = f'<div style="font-size:11px"><b style="color:{CHAIN_COLOR}">Active chain</b> {text}</div>'
    else:
        line = '<div style="font-size:11px;color:#6b7280">No module is behaviour-activated (random exploration).</div>'
    state_lines = "".join(
        f'<div style="font-size:10px;color:#4b5563">{html.escape(str(k))} state: {html.escape(str(v))}</div>'
        for k, v in states.items()
    )
    return line + state_lines
