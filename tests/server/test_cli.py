"""The `mlrl-lab` command line: list, a refused scenario name and a refused bench length."""

from __future__ import annotations

import subprocess
import sys

from tests.server.conftest import REPO


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "server.cli", *args], cwd=REPO, capture_output=True, text=True, timeout=60
    )


def test_list_prints_one_line_per_scenario() -> None:
    result = _cli("list")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert any(line.startswith("navigation") and "S3" in line for line in lines), lines


def test_serve_refuses_unknown_scenario() -> None:
    result = _cli("serve", "--scenario", "volleyball", "--port", "0")
    assert result.returncode == 2
    assert "--scenario: unknown scenario 'volleyball'; allowed: navigation" in result.stderr


def test_bench_refuses_fewer_steps_than_stretches() -> None:
    result = _cli("bench", "--steps", "5")
    assert result.returncode == 2
    assert "--steps: need at least 20 (one per stretch), got 5" in result.stderr
