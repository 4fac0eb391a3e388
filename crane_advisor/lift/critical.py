"""Whether a lift is a critical lift, and why.

ASME P30.1 (planning for load handling activities) asks for a critical-lift plan where the
lift's risk calls for one and leaves the criteria to the user's procedure; a common one, and
this tool's, is a gross load of :data:`CRITICAL_UTILISATION` (75 %) of the rated load or more.
A lift over people or near power lines, or a tandem lift, is critical too; those reasons come
with the lift file that describes them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from crane_advisor.lift.outcome import Lift

__all__ = ["CRITICAL_UTILISATION", "critical_reasons"]

#: Utilisation (gross load / rated load) from which a lift is critical.
CRITICAL_UTILISATION = 0.75


def critical_reasons(lift: "Lift") -> list[str]:
    """Why ``lift`` is a critical lift, in words (empty: it is not).

    Parameters
    ----------
    lift : Lift
        The checked lift.

    Returns
    -------
    list of str
        e.g. ``["utilisation 92 % of the rated load, at or above 75 %"]``; a lift that is not
        rated here is critical too (its utilisation is unknown).
    """
    if lift.utilisation is None:
        return ["the load is not rated here: its utilisation is unknown"]
    if lift.utilisation >= CRITICAL_UTILISATION:
        return [f"utilisation {100 * lift.utilisation:.0f} % of the rated load, at or above"
                f" {100 * CRITICAL_UTILISATION:.0f} %"]
    return []
