"""Dynamic safe-speed envelope: batches of slews for every chart cell, with and without shaping.

For each chart cell (boom length x radius) with the hanging load at the rated load (or
a fraction of the tipping load) a sweep finds

* the failure map: unshaped slews at fractions of the drive's max slew speed (the
  seed's Fig. 3a), tipped or not, with the minimum stability margin;
* the maximum safe slew speed, unshaped and shaped: the largest V such that every
  scanned speed up to V was simulated safe (:mod:`.scan`). A scanned slew ends once a
  tested bound proves its verdict for the rest (:mod:`crane_advisor.dynamics.rest_bound`), and the
  slew at V is simulated to its end for the metrics reported: the same results as
  simulating every slew to its end (``early_stop=False``), in less time.

Every simulation is cached on disk (:mod:`.cache`) the moment it finishes, so a rerun
is instant and an interrupted sweep resumes without losing finished work
(:mod:`.runner`); a lift's whole slews (:mod:`.slew_store`) and the model's chart cells
(:mod:`.cell_cache`) are kept in the same file; the scans may run on a dask.distributed cluster instead of local worker
processes (:mod:`.cluster`, an optional extra). Settings and rows are pydantic models
(:mod:`.settings`).

The layer imports :mod:`crane_advisor.core`, :mod:`crane_advisor.crane_spec`,
:mod:`crane_advisor.shapers`, :mod:`crane_advisor.statics`, :mod:`crane_advisor.dynamics`
and :mod:`crane_advisor.engines`; dask only for ``--scheduler``.
"""

from crane_advisor.envelope.cache import ResultCache, case_key, code_version, default_cache_dir
from crane_advisor.envelope.runner import compute_envelope, compute_envelopes, plan_cells
from crane_advisor.envelope.scan import scan_max_safe_speed
from crane_advisor.envelope.settings import (
    Envelope,
    EnvelopeRow,
    EnvelopeSettings,
    FailurePoint,
    NotSimulated,
    ScanResult,
)

__all__ = [
    "Envelope",
    "EnvelopeRow",
    "EnvelopeSettings",
    "FailurePoint",
    "NotSimulated",
    "ResultCache",
    "ScanResult",
    "case_key",
    "code_version",
    "compute_envelope",
    "compute_envelopes",
    "default_cache_dir",
    "plan_cells",
    "scan_max_safe_speed",
]
