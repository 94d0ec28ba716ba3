"""The core stays pure: importing it pulls in no world, server or viewer."""

import subprocess
import sys


def test_core_imports_only_numpy_and_scipy() -> None:
    code = (
        "import sys, mlrl_core\n"
        "bad = [m for m in ('pybullet', 'fastapi', 'viser', 'uvicorn', 'gymnasium', 'scenarios', 'server')"
        " if m in sys.modules]\n"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
