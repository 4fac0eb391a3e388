"""The result cache: every finished simulation on disk (SQLite), keyed so that a
changed spec, engine, case, library version or result-computing module never
returns an old answer.

The cache can never break a run nor change an answer: a damaged file is set aside and
a new one started, a folder that cannot be written means no cache for the run, a
failed read is a miss, a failed write is dropped, and a stored row that is not a valid
record is a miss. Each problem is reported once through a ``warn`` callback (a
:class:`CacheWarning` by default), never raised.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import time
import warnings
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError

from crane_advisor import __version__
from crane_advisor.core.user_cache import default_cache_dir, homeless
from crane_advisor.dynamics.outcome import Outcome

__all__ = [
    "PRESENTATION_MODULES",
    "SCHEMA_VERSION",
    "CacheWarning",
    "SimRecord",
    "ResultCache",
    "case_key",
    "code_version",
    "result_modules",
    "default_cache_dir",
]

#: Package files that cannot change a simulation's result (display, documents, the
#: command line, advice drawn from results; the lift's wind force and ground enter a
#: simulation only through its case, which is in the key). Every other module is hashed
#: into the key.
PRESENTATION_MODULES = frozenset({
    "__init__.py", "__main__.py", "core/files.py", "core/formatting.py", "statics/wind.py", "statics/ground.py",
    "lift/", "cli/", "report/",
})

_PACKAGE = Path(__file__).resolve().parents[1]


class SimRecord(BaseModel):
    """What the envelope keeps of one simulated slew: its verdict and metrics.

    Fresh and cached results both pass through this model, so they are identical,
    float for float, and a stored row of the wrong shape is a cache miss.

    Attributes
    ----------
    outcome : Outcome
        How the slew ended (:class:`~crane_advisor.dynamics.outcome.Outcome`).
    tipped, reached_target : bool
        The slew's verdicts (:class:`~crane_advisor.dynamics.result.SlewResult`).
    min_stability_margin : float
        Least stability margin.
    peak_swing_deg : float
        Largest rope swing.
    peak_side_load_n : float
        Largest boom side load at the tip, N.
    completion_time_s, residual_swing_deg : float or None
        When the slew came to rest, and the largest swing after.
    refined, unresolved : bool
        Re-run at a finer step; near its threshold without a possible re-run.
    decided_at_s : float or None
        Stopped early with the rest bounded: margin and swings are bounds.
    """

    # non-finite numbers are written as such (the default, null, would read back as None)
    model_config = ConfigDict(extra="ignore", frozen=True, ser_json_inf_nan="constants")

    outcome: Outcome
    tipped: bool
    reached_target: bool
    min_stability_margin: float
    peak_swing_deg: float
    peak_side_load_n: float
    completion_time_s: float | None
    residual_swing_deg: float | None
    refined: bool
    unresolved: bool
    decided_at_s: float | None = None  # stopped early with the rest bounded: margin and swings are bounds


def result_modules(package: Path = _PACKAGE) -> list[str]:
    """Package-relative paths of the modules whose code decides a simulation's result:
    every ``.py`` file of ``package`` except :data:`PRESENTATION_MODULES`.

    Parameters
    ----------
    package : Path
        The package's folder.

    Returns
    -------
    list of str
    """
    out = []
    for path in sorted(package.rglob("*.py")):
        rel = path.relative_to(package).as_posix()
        if rel in PRESENTATION_MODULES or any(rel.startswith(p) for p in PRESENTATION_MODULES if p.endswith("/")):
            continue
        out.append(rel)
    return out


@cache
def code_version(package: Path = _PACKAGE) -> str:
    """Version plus a hash of the :func:`result_modules` of ``package`` (this one by
    default) and the versions of the libraries that compute results."""
    from importlib.metadata import PackageNotFoundError, version

    digest = hashlib.sha256(__version__.encode())
    for name in result_modules(package):
        digest.update(name.encode())
        digest.update((package / name).read_bytes())
    for library in ("numpy", "scipy", "numba", "pybullet", "mujoco"):  # mujoco: the optional engine
        try:
            digest.update(f"{library}={version(library)}".encode())
        except PackageNotFoundError:
            digest.update(f"{library}=absent".encode())
    return f"{__version__}+{digest.hexdigest()[:12]}"


def case_key(spec_digest: str, engine: str, version: str, case: dict[str, Any]) -> str:
    """The cache key of one simulation: SHA-256 over the ``spec_digest``, the ``engine``,
    the code ``version`` and every field of the ``case``
    (:meth:`crane_advisor.dynamics.case.SlewCase.key`).

    Parameters
    ----------
    spec_digest : str
        The spec's digest.
    engine : str
        The engine's name.
    version : str
        :func:`code_version`.
    case : dict
        The case as plain data.

    Returns
    -------
    str
        64 hex digits.
    """
    text = json.dumps({"spec": spec_digest, "engine": engine, "code": version, "case": case}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


class CacheWarning(UserWarning):
    """A problem with the result cache: reported, never raised. The sweep goes on and
    its results are those of a run without a cache."""


#: ``PRAGMA user_version`` of a crane-advisor cache (0: written before it was set).
SCHEMA_VERSION = 1
_COLUMNS = [("key", "TEXT", 1), ("result", "TEXT", 0)]  # name, declared type, primary-key position
_DAMAGE = frozenset({11, 26})  # SQLITE_CORRUPT, SQLITE_NOTADB: the file is not a sound database
_NOT_KEPT = "results are not kept on disk in this run"


def _reason(error: BaseException) -> str:
    return str(error) or type(error).__name__


def _is_damage(error: sqlite3.Error) -> bool:
    return ((getattr(error, "sqlite_errorcode", None) or 0) & 0xFF) in _DAMAGE


def _python_warning(message: str) -> None:
    warnings.warn(message, CacheWarning, stacklevel=3)


class ResultCache:
    """Finished simulations on disk, one SQLite row each, committed as they finish.

    ``directory`` None is no cache: every lookup misses and nothing is written. A
    problem (a damaged file, a folder or file that cannot be written, a full disk) is
    reported once through ``warn`` (default: a :class:`CacheWarning`) and the cache then
    behaves as no cache; no method raises for it.

    Parameters
    ----------
    directory : Path or None
        The cache's folder (None: no cache).
    warn : callable, optional
        Called with each problem's message.
    """

    def __init__(self, directory: Path | None, warn: Callable[[str], None] | None = None) -> None:
        self.path = None if directory is None else Path(directory) / "simulations.sqlite"
        self.warn = warn or _python_warning
        self._db: sqlite3.Connection | None = None
        self._bad_rows = False

    @property
    def directory(self) -> Path | None:
        """The folder in use; None when there is no cache or it was given up."""
        return None if self.path is None else self.path.parent

    def prepare(self) -> Path | None:
        """Create or check the database, in write-ahead-log mode (once, before workers
        open it: switching the journal mode needs the database to itself).

        A damaged database (not SQLite, failing its integrity check, of another schema)
        is renamed ``simulations.sqlite.corrupt-<time>`` and a new one is started. A
        folder or file that cannot be written gives up the cache for the run. Either is
        reported once through ``warn``.

        Returns
        -------
        Path or None
            The folder workers should open; None if there is no cache to use.
        """
        if self.path is None:
            return None
        try:
            if homeless(self.path):  # default_cache_dir found no home directory
                raise OSError("no home directory: HOME is unset and the user has none")
            self.path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
            damage = self._create()
        except (OSError, ValueError, sqlite3.Error) as error:  # ValueError: a NUL in the path
            self._give_up(f"the result cache {self.path} cannot be used ({_reason(error)}); {_NOT_KEPT}")
            return None
        if damage is None:
            return self.directory
        try:
            aside = self._set_aside()
            again = self._create()
            if again is not None:
                raise sqlite3.DatabaseError(f"the new file: {again}")
        except (OSError, sqlite3.Error) as error:
            self._give_up(f"the result cache {self.path} is damaged ({damage}) and could not be replaced"
                          f" ({_reason(error)}); {_NOT_KEPT}")
            return None
        self.warn(f"the result cache {self.path} was damaged ({damage}): set aside as {aside.name},"
                  " and a new cache was started")
        return self.directory

    def _create(self) -> str | None:
        """Open, check and (if new) create the database: the damage found, else None.
        Raises sqlite3.Error or OSError when the file cannot be opened or written."""
        assert self.path is not None
        db = sqlite3.connect(self.path, timeout=60.0, isolation_level=None)
        try:
            check = [row[0] for row in db.execute("PRAGMA quick_check").fetchall()]
            if check != ["ok"]:
                return "integrity check: " + "; ".join(map(str, check[:3]))
            version = db.execute("PRAGMA user_version").fetchone()[0]
            if version not in (0, SCHEMA_VERSION):
                return f"schema version {version}, not {SCHEMA_VERSION}"
            tables = {row[0] for row in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")
                      if not row[0].startswith("sqlite_")}  # not SQLite's own (statistics, sequences)
            if tables - {"sims"}:
                return f"not a crane-advisor cache: tables {', '.join(sorted(tables))}"
            columns = [(row[1], str(row[2]).upper(), row[5]) for row in db.execute("PRAGMA table_info(sims)")]
            if columns and columns != _COLUMNS:
                return f"table sims has columns {', '.join(f'{c[0]} {c[1]}' for c in columns)}, not key, result"
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("CREATE TABLE IF NOT EXISTS sims (key TEXT PRIMARY KEY, result TEXT NOT NULL)")
            db.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")  # a write: proves the file can be written
        except sqlite3.DatabaseError as error:
            if _is_damage(error):
                return _reason(error)
            raise
        finally:
            db.close()
        return None

    def _set_aside(self) -> Path:
        """Rename the database (and its write-ahead log) ``<name>.corrupt-<time>``."""
        assert self.path is not None
        stamp = time.strftime("%Y%m%dT%H%M%S")
        aside = self.path.with_name(f"{self.path.name}.corrupt-{stamp}")
        n = 1
        while aside.exists():
            n += 1
            aside = self.path.with_name(f"{self.path.name}.corrupt-{stamp}-{n}")
        self.path.rename(aside)
        for suffix in ("-wal", "-shm"):
            companion = self.path.with_name(self.path.name + suffix)
            if companion.exists():
                companion.rename(aside.with_name(aside.name + suffix))
        return aside

    def _give_up(self, message: str) -> None:
        """No cache from now on; ``message`` reported."""
        self.close()
        self.path = None
        self.warn(message)

    def _connect(self) -> sqlite3.Connection | None:
        if self._db is None and self.path is not None:
            try:
                self._db = sqlite3.connect(self.path, timeout=60.0, isolation_level=None)
            except sqlite3.Error as error:
                self._give_up(f"the result cache {self.path} cannot be opened ({_reason(error)}); {_NOT_KEPT}")
                return None
            self._db.text_factory = bytes  # undecodable text is a bad row, not an error
        return self._db

    def get(self, key: str) -> SimRecord | None:
        """The stored record of ``key``; None if absent, not a valid record (of the
        wrong shape, NULL, not JSON, not text), or the cache cannot be read.

        Parameters
        ----------
        key : str
            :func:`case_key`.

        Returns
        -------
        SimRecord or None
        """
        stored = self.get_text(key)
        if stored is None:
            return None
        (row,) = stored
        try:
            if not isinstance(row, bytes | str):
                raise TypeError(type(row).__name__)
            return SimRecord.model_validate_json(row, strict=True)
        except (ValidationError, TypeError, ValueError):
            self.bad_row()
            return None

    def get_text(self, key: str) -> Any:
        """The stored value of ``key`` as it is in the database, in a 1-tuple (None if absent or the
        cache cannot be read; a stored NULL is ``(None,)``, a bad row); the caller validates it
        (:meth:`get` as a :class:`SimRecord`).

        Parameters
        ----------
        key : str
            The key.

        Returns
        -------
        tuple of one object, or None
            Normally ``(bytes,)``.
        """
        db = self._connect()
        if db is None:
            return None
        try:
            row = db.execute("SELECT result FROM sims WHERE key = ?", (key,)).fetchone()
        except sqlite3.Error as error:
            self._give_up(f"the result cache {self.path} cannot be read ({_reason(error)}); {_NOT_KEPT}")
            return None
        return None if row is None else (row[0],)

    def bad_row(self) -> None:
        """Report, once, that a stored value was not a valid result (it is simulated again)."""
        if not self._bad_rows:
            self._bad_rows = True
            self.warn(f"the result cache {self.path} holds rows that are not valid results;"
                      " they are simulated again and replaced")

    def put(self, key: str, record: SimRecord) -> None:
        """Store ``record`` under ``key`` (committed at once); a failed write gives up
        the cache for the rest of the run.

        Parameters
        ----------
        key : str
            :func:`case_key`.
        record : SimRecord
            The simulation's record.
        """
        self.put_text(key, record.model_dump_json())

    def put_text(self, key: str, text: str) -> None:
        """Store ``text`` under ``key``, as :meth:`put` does a record's JSON.

        Parameters
        ----------
        key : str
            The key.
        text : str
            JSON.
        """
        db = self._connect()
        if db is None:
            return
        try:
            db.execute("INSERT OR REPLACE INTO sims (key, result) VALUES (?, ?)", (key, text))
        except sqlite3.Error as error:
            self._give_up(f"the result cache {self.path} cannot be written ({_reason(error)});"
                          " results are not kept on disk for the rest of this run")

    def close(self) -> None:
        """Close the connection."""
        if self._db is not None:
            try:
                self._db.close()
            except sqlite3.Error:
                pass
            self._db = None
