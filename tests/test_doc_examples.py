"""Every command, YAML snippet and Python session shown in README.md and docs/**/*.md runs,
and gives what the page shows (see ``tests/doc_examples.py`` for the conventions).

The commands run as a user runs them: ``python -m crane_advisor`` in a fresh folder per
page holding copies of ``crane_specs/`` and ``examples/``, so that whatever they write
stays there. The result cache of all of them is one folder for the session
(``XDG_CACHE_HOME``), so that a simulation shown on two pages is run once.
"""

from __future__ import annotations

import copy
import doctest
import hashlib
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from tests import doc_examples as dx

#: Commands that are shown but not run here, by their first word, and why.
NOT_RUN = {
    "make": "set-up and developer commands (make demo/test build the environment these tests run in)",
    "pip": "installs packages",
    "dask": "starts cluster processes (tests/test_dask.py runs a real scheduler and workers on 127.0.0.1)",
    "source": "changes the shell it runs in",
}


def _skip_reason(command: dx.Command) -> str | None:
    """Why a crane-advisor command is shown but not run (None: it is run)."""
    if command.argv[1:2] == ["drive"] and "--headless" not in command.argv:
        return "drive opens PyBullet's GUI for a person at the keyboard (tests/test_drive.py replays it headless)"
    if any(arg.startswith("tcp://") for arg in command.argv):
        return "needs a dask cluster at that address (tests/test_dask.py runs a real one on 127.0.0.1)"
    return None


#: YAML blocks expected to fail until the package changes: text in the block -> reason.
#: Strict: when the package is fixed the test passes, which fails the run: delete the entry.
KNOWN_TO_FAIL: dict[str, str] = {}

PAGES = dx.pages()
COMMANDS = [c for page in PAGES for c in dx.page_commands(page)]
YAML_BLOCKS = [b for page in PAGES for b in dx.blocks(page) if b.language == "yaml"]
PYCON_BLOCKS = [b for page in PAGES for b in dx.blocks(page) if b.language == "pycon"]
TIMEOUT_S = 900


# --- the pages' blocks ------------------------------------------------------------------------

@pytest.mark.parametrize("page", PAGES, ids=dx.page_id)
def test_every_code_block_is_one_the_tests_know(page: Path) -> None:
    unknown = [f"{b.where}: ```{b.language}" for b in dx.blocks(page) if b.language not in dx.KNOWN_LANGUAGES]
    assert not unknown, f"code blocks in a language the tests do not run (use one of {sorted(dx.KNOWN_LANGUAGES)}):" \
                        f" {unknown}"


def test_the_pages_have_examples() -> None:
    """The extraction finds what is there (a broken reader would test nothing)."""
    assert len(PAGES) >= 10
    assert len(COMMANDS) >= 25 and len(YAML_BLOCKS) >= 3 and PYCON_BLOCKS
    assert sum(c.shown is not None and bool(c.shown) for c in COMMANDS) >= 3


@pytest.mark.parametrize("page", PAGES, ids=dx.page_id)
def test_links_and_images_point_to_files(page: Path) -> None:
    """Relative links and images of a page name files of the repository (Sphinx checks the
    docs' own cross-references; this covers README.md too)."""
    import re

    missing = []
    for match in re.finditer(r"\]\(([^)#\s]+)(#[^)\s]*)?\)", page.read_text()):
        target = match[1]
        if re.match(r"^[a-z]+:", target):  # http:, https:, mailto:
            continue
        if not (page.parent / target).exists():
            missing.append(target)
    assert not missing, f"{dx.page_id(page)} links to missing files: {missing}"


# --- commands ---------------------------------------------------------------------------------

@pytest.fixture(scope="session")
def doc_session(tmp_path_factory: pytest.TempPathFactory, session_cache_home: Path) -> dict:
    """One result cache for every command, a work folder per page, and the results so far."""
    return {"cache": session_cache_home, "folders": {}, "results": {}, "by_key": {}, "factory": tmp_path_factory}


def _folder(session: dict, page: Path) -> Path:
    """The page's work folder: copies of the shipped specs and examples, and the files its
    YAML blocks name (``# NAME.yaml:``)."""
    folders = session["folders"]
    if page not in folders:
        folder = session["factory"].mktemp(f"doc-{page.stem}")
        for name in ("crane_specs", "examples"):
            shutil.copytree(dx.ROOT / name, folder / name, ignore=shutil.ignore_patterns("output"))
        for block in dx.blocks(page):
            if block.language == "yaml" and dx.FILE_MARKER.match(block.header):
                name = dx.FILE_MARKER.match(block.header)["name"]
                (folder / name).write_text(yaml.safe_dump(_spec_of(block)[0], sort_keys=False))
        folders[page] = folder
    return folders[page]


def _run(session: dict, command: dx.Command) -> tuple[int, list[str], float]:
    """Run ``command`` in its page's folder (after the page's earlier commands, which it may
    need): exit code, output lines (stdout and stderr as a terminal shows them), seconds."""
    results = session["results"]
    key = (command.block.page, command.index)
    if key in results:
        return results[key]
    for earlier in dx.page_commands(command.block.page)[:command.index]:
        if earlier.argv[0] == "crane-advisor" and _skip_reason(earlier) is None:
            _run(session, earlier)
    folder = _folder(session, command.block.page)
    # the same command on the same input files gives the same output: run it once
    inputs = {a: hashlib.sha256((folder / a).read_bytes()).hexdigest() for a in command.argv if (folder / a).is_file()}
    same = (tuple(command.argv), tuple(sorted(inputs.items())))
    if same in session["by_key"]:
        results[key] = session["by_key"][same]
        return results[key]
    env = dict(os.environ, XDG_CACHE_HOME=str(session["cache"]), MPLBACKEND="Agg", NO_COLOR="1")
    env.pop("COLUMNS", None)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "crane_advisor", *command.argv[1:]], cwd=folder, env=env,
                          stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=TIMEOUT_S)
    results[key] = session["by_key"][same] = (done.returncode, done.stdout.splitlines(), time.perf_counter() - start)
    return results[key]


@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: f"{c.where} {' '.join(c.argv[:2])}")
def test_command_runs_as_shown(command: dx.Command, doc_session: dict) -> None:
    if command.argv[0] != "crane-advisor":
        if command.argv[0] not in NOT_RUN:
            pytest.fail(f"{command.where}: '{command.argv[0]}' is neither crane-advisor nor listed in NOT_RUN")
        pytest.skip(f"not run: {NOT_RUN[command.argv[0]]}")
    reason = _skip_reason(command)
    if reason:
        pytest.skip(f"not run: {reason}")
    code, output, _ = _run(doc_session, command)
    shown = "\n".join(output[-30:])
    assert code == command.exit_code, f"{command.where}: `{command.text}` exited {code}, " \
                                      f"not {command.exit_code}; its output ended:\n{shown}"
    if command.shown:
        problem = dx.compare(command.shown, output)
        assert problem is None, f"{command.where}: `{command.text}`: {problem}"


# --- YAML -------------------------------------------------------------------------------------

def _spec_of(block: dx.Block) -> tuple[dict, str]:
    """The spec a YAML block stands for: the block itself when complete (it has a ``name``),
    else the block merged into its base spec; and what it is called in messages."""
    data = yaml.safe_load(block.text)
    assert isinstance(data, dict), f"{block.where}: a YAML example is a mapping, not {type(data).__name__}"
    if "name" in data:
        return data, block.where
    match = dx.BASE_MARKER.search(block.header)
    base_name = match["base"] if match else "crane_specs/lab-crane.yaml"
    base = yaml.safe_load((dx.ROOT / base_name).read_text())
    return _merge(base, data), f"{block.where} merged into {base_name}"


def _merge(base: dict, part: dict) -> dict:
    """``part`` over ``base``: mappings merged key by key, everything else replaced."""
    out = copy.deepcopy(base)
    for key, value in part.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _yaml_param(block: dx.Block):
    marks = [pytest.mark.xfail(strict=True, reason=reason) for text, reason in KNOWN_TO_FAIL.items()
             if text in block.text]
    return pytest.param(block, id=block.where, marks=marks)


@pytest.mark.parametrize("block", [_yaml_param(b) for b in YAML_BLOCKS])
def test_yaml_example_is_a_valid_spec(block: dx.Block) -> None:
    from crane_advisor import CraneSpec, SpecError, parse_spec

    data = yaml.safe_load(block.text)
    assert isinstance(data, dict), f"{block.where}: not a mapping"
    unknown = set(data) - set(CraneSpec.model_fields)
    assert not unknown, f"{block.where}: not a spec section: {sorted(unknown)}"
    spec, name = _spec_of(block)
    if dx.INVALID_MARKER in block.header:
        with pytest.raises(SpecError):
            parse_spec(spec, name)
    else:
        try:
            parse_spec(spec, name)
        except SpecError as error:
            pytest.fail(f"{name}: {error}")


# --- Python sessions --------------------------------------------------------------------------

@pytest.mark.parametrize("block", PYCON_BLOCKS, ids=lambda b: b.where)
def test_python_session_runs_as_shown(block: dx.Block, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    shutil.copytree(dx.ROOT / "crane_specs", tmp_path / "crane_specs")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    test = doctest.DocTestParser().get_doctest(block.text, {}, block.where, str(block.page), block.line)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    report: list[str] = []
    runner.run(test, out=report.append)
    assert runner.failures == 0, "".join(report)


# --- the generated measurements page ----------------------------------------------------------

def test_the_measurements_page_is_generated_from_its_data() -> None:
    """docs/measurements.md is benchmarks/measure.py's rendering of docs/measurements.json
    (regenerate: python benchmarks/measure.py --render), and every quoted figure says where
    it came from."""
    import importlib.util
    import json

    spec = importlib.util.spec_from_file_location("measure", dx.ROOT / "benchmarks" / "measure.py")
    assert spec and spec.loader
    measure = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(measure)
    data = json.loads((dx.DOCS / "measurements.json").read_text())
    assert (dx.DOCS / "measurements.md").read_text() == measure.render(data)
    assert data["tests"]["count"] > 1000 and data["tests"]["date"]
    entries = [data["setup"], *data["benchmarks"].values(), *data["commands"].values()]
    for entry in entries:
        assert entry["source"] in ("measured", "quoted")
        assert entry.get("label") if entry["source"] == "quoted" else entry.get("date") and entry.get("machine")
    assert [k for k in data["benchmarks"]] == [measure.benchmark_id(n, a) for n, a in measure.benchmarks()]
