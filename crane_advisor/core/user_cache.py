"""The user's cache folder: where crane-advisor keeps what it can compute again (finished
simulations, the model's chart grids, pint's parsed unit definitions).
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["default_cache_dir", "homeless"]


def default_cache_dir() -> Path:
    """``$XDG_CACHE_HOME/crane-advisor``, else ``~/.cache/crane-advisor``.

    A relative ``XDG_CACHE_HOME`` is ignored (as the XDG spec asks), and so is an empty
    or relative ``HOME`` (the password database is asked instead). With no home
    directory at all the path starts with a literal ``~``, which the result cache reports
    as unusable instead of creating a folder named ``~`` (and pint's cache is not used).

    Returns
    -------
    Path
    """
    base = os.environ.get("XDG_CACHE_HOME", "")
    if os.path.isabs(base):
        return Path(base) / "crane-advisor"
    home = _home()
    return Path(home or "~") / ".cache" / "crane-advisor"


def homeless(path: Path) -> bool:
    """Whether ``path`` is under the literal ``~`` that :func:`default_cache_dir` gives when
    there is no home directory: no cache is to be made there.

    Parameters
    ----------
    path : Path
        A cache folder or a file in it.

    Returns
    -------
    bool

    Examples
    --------
    >>> homeless(Path("~") / ".cache" / "crane-advisor"), homeless(Path("/home/ann/.cache"))
    (True, False)
    """
    return path.parts[:1] == ("~",)


def _home() -> str | None:
    """The user's home directory: an absolute ``HOME``, else the password database."""
    home = os.environ.get("HOME", "")
    if os.path.isabs(home):
        return home
    try:
        import pwd

        home = pwd.getpwuid(os.getuid()).pw_dir
    except (ImportError, KeyError, AttributeError):  # no password database (Windows) or no entry
        home = os.path.expanduser("~") if "HOME" not in os.environ else ""
    return home if os.path.isabs(home) else None
