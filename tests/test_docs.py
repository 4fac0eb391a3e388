"""The documentation site builds, with warnings as errors.

The Markdown pages, the generated API reference (autosummary over the whole package, so a
new or moved module is built too) and every cross-reference: ``sphinx-build -W --keep-going``
fails on any warning and names all of them. None is tolerated: a docstring's warning is fixed
in the docstring.
"""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"

pytestmark = pytest.mark.skipif(importlib.util.find_spec("sphinx") is None,
                                reason="sphinx is not installed: pip install 'crane-advisor[docs]' (make test has it)")


def test_the_site_builds_without_warnings(tmp_path: Path) -> None:
    # a copy of docs/, so that the generated API pages of an earlier build (of modules that
    # may no longer exist) are not read, and nothing is written into the working tree
    source = tmp_path / "docs"
    shutil.copytree(DOCS, source, ignore=shutil.ignore_patterns("_build", "api"))
    done = subprocess.run(
        # -j auto: 79 -> 55 s on 2 cores
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html", "-q", "-j", "auto",
         "-d", str(tmp_path / "doctrees"),
         str(source), str(tmp_path / "html")],
        cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0 and "WARNING" not in done.stderr and "ERROR" not in done.stderr, done.stderr[-20000:]
    html = tmp_path / "html"
    assert (html / "index.html").is_file() and (html / "measurements.html").is_file()
    api = html / "api"
    modules = sorted(p.stem for p in api.glob("crane_advisor*.html"))
    assert "crane_advisor" in modules and len(modules) >= 20, modules
