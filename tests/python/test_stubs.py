"""The type stubs of the compiled core agree with the module (``mypy.stubtest``)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ALLOWLIST = ROOT / "tests" / "stubtest-allowlist.txt"


def test_core_stubs_match_the_compiled_module() -> None:
    pytest.importorskip("mypy.stubtest")
    cmd = [sys.executable, "-m", "mypy.stubtest", "stickslip._core", "--allowlist", str(ALLOWLIST)]
    # --concise: one line per problem; stubtest also reports unused allowlist entries.
    done = subprocess.run(
        [*cmd, "--concise"], cwd=ROOT, capture_output=True, text=True, timeout=300, check=False
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_allowlist_entries_are_commented() -> None:
    lines = [ln.strip() for ln in ALLOWLIST.read_text().splitlines()]
    previous = ""
    for line in lines:
        if line and not line.startswith("#"):
            assert "#" in line or previous.startswith("#"), f"uncommented entry: {line}"
        previous = line
