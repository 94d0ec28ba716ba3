"""The activation bars and layer graph HTML: colours follow g, every module is drawn, the chain is marked."""

from __future__ import annotations

import re

from server.viewer_graph import CHAIN_COLOR, activation_bars_html, g_color, layer_graph_html, layer_views
from tests.server.test_viewer import STRUCTURE


def test_g_color_runs_from_purple_to_yellow_and_greys_the_unknown() -> None:
    assert g_color(0.0) == "#440154"
    assert g_color(1.0) == "#fde725"
    assert g_color(2.0) == "#fde725"  # clipped, not an error
    assert g_color(None) == g_color(float("nan")) == "#d1d5db"
    assert g_color(0.5) == "#21918c"


def test_layer_views_follow_the_structure_or_group_ids_by_layer() -> None:
    views = layer_views(STRUCTURE, {})
    assert [(v.id, v.level, len(v.modules)) for v in views] == [("L1", 1, 3), ("L2", 2, 1)]
    fallback = layer_views(None, {"L1.m0": 0.1, "L2.m0": 0.2, "L1.m1": 0.3})
    assert [(v.id, v.modules) for v in fallback] == [("L1", ("L1.m0", "L1.m1")), ("L2", ("L2.m0",))]


def test_bars_scale_with_g_and_outline_the_chain() -> None:
    activations = {"g": {"L1.m0": 1.0, "L1.m1": 0.25, "L2.m0": float("nan")}, "chain": ["L2.m0", "L1.m0"]}
    out = activation_bars_html(STRUCTURE, activations)
    assert out.count('data-module="L') == 4
    assert "height:100%;min-height:2px;background:#fde725" in out and "height:25%" in out
    assert "height:0%;min-height:0px;background:#d1d5db" in out  # NaN: no estimate, no stub
    # The top level is listed first, as in the paper's figures.
    assert out.index('data-module="L2.m0"') < out.index('data-module="L1.m0"')
    assert out.count(f"outline:2px solid {CHAIN_COLOR}") == 2


def test_graph_highlights_the_chain_edges_and_nodes() -> None:
    out = layer_graph_html(STRUCTURE, {"g": {"L1.m2": 0.9}, "chain": ["L2.m0", "L1.m2"], "states": {"L1": "cell 2"}})
    assert len(re.findall(r"<circle ", out)) == 4
    assert len(re.findall(rf'<line [^>]*stroke="{CHAIN_COLOR}"', out)) == 1
    assert len(re.findall(rf'<circle [^>]*stroke="{CHAIN_COLOR}"', out)) == 2
    assert "L2.m0 → L1.m2" in out and "L1 state: cell 2" in out


def test_empty_hierarchy_explains_itself() -> None:
    assert "No learning modules yet" in activation_bars_html(None, None)
    assert "appears once the first modules exist" in layer_graph_html(None, {"g": {}})
