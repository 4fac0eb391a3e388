"""The unit factors kept between runs: the size pint gave a unit expression in a field's unit
(``"ft^1 -> m"``: 0.3048), in ``units.json`` in the user's cache folder
(:func:`~crane_advisor.core.user_cache.default_cache_dir`), so that a later run reading the same
units does not import pint (:mod:`crane_advisor.core.units` asks pint only for a factor it has
not kept).

The file holds for one copy of pint and of the code that asks it: its key is pint's installed
``__init__.py`` (path, time and size), the SHA-256 of pint's definition files and of
``units.py`` and this module (their refusals and their reading); a digest over the key and the
factors catches a file changed by hand or half written. A file that does not hold, or that
cannot be read, is read as no factor kept; a folder that cannot be written keeps none. Only
factors pint gave are kept: a refused unit is asked again each time.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
from functools import cache
from pathlib import Path

from crane_advisor.core.files import write_atomic
from crane_advisor.core.user_cache import default_cache_dir, homeless

__all__ = ["saved_factors", "save_factors", "MAX_KEPT", "MAX_KEPT_BYTES"]

#: The most unit factors kept, and the largest file of them read, bytes: a program reading
#: thousands of distinct unit expressions keeps the first ones.
MAX_KEPT = 1000
MAX_KEPT_BYTES = 1_000_000


def _factors_file() -> Path | None:
    """Where the factors are kept, or None (no home directory)."""
    folder = default_cache_dir()
    return None if homeless(folder) else folder / "units.json"


@cache
def _factors_key() -> str | None:
    """What the kept factors hold for (the module docstring); None where there are no such files
    to read (a frozen build): then no factor is kept."""
    try:
        spec = importlib.util.find_spec("pint")
        origin = Path(spec.origin)  # type: ignore[union-attr, arg-type]
        installed = origin.stat()
        definitions = hashlib.sha256(b"".join(f.read_bytes() for f in sorted(origin.parent.glob("*.txt"))))
        here = Path(__file__)
        code = hashlib.sha256(here.with_name("units.py").read_bytes() + here.read_bytes())
    except (OSError, ImportError, AttributeError, TypeError, ValueError):
        return None
    return f"{origin}:{installed.st_mtime_ns}:{installed.st_size}:{definitions.hexdigest()}:{code.hexdigest()}"


def _factors_digest(key: str, factors: dict[str, float]) -> str:
    return hashlib.sha256(json.dumps([key, factors], sort_keys=True).encode()).hexdigest()


@cache
def saved_factors() -> dict[str, float]:
    """The factors kept by earlier runs, by quantity key; the same dict for the rest of the
    process (the caller adds to it what pint gives it).

    Returns
    -------
    dict of str to float
        Empty when the file does not hold (the module docstring).
    """
    path, key = _factors_file(), _factors_key()
    if path is None or key is None:
        return {}
    try:
        if path.stat().st_size > MAX_KEPT_BYTES:
            return {}
        data = json.loads(path.read_text(encoding="utf-8"))
        factors = data["factors"]
        if data["key"] == key and data["digest"] == _factors_digest(key, factors):
            return {str(k): float(v) for k, v in factors.items()}
    except (OSError, ValueError, TypeError, KeyError, AttributeError):  # none kept, or not readable
        pass
    return {}


def save_factors(factors: dict[str, float]) -> None:
    """Keep ``factors`` for later runs, written atomically; nothing where the folder cannot be
    written, the key cannot be made, or there are more than :data:`MAX_KEPT`.

    Parameters
    ----------
    factors : dict of str to float
        The factors by quantity key (:func:`saved_factors` and what was added to it).
    """
    path, key = _factors_file(), _factors_key()
    if path is None or key is None or len(factors) > MAX_KEPT:
        return
    text = json.dumps({"key": key, "digest": _factors_digest(key, factors), "factors": factors}, sort_keys=True)
    try:
        write_atomic(path, text)
    except OSError:
        pass
