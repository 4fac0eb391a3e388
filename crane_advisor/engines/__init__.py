"""Simulation engines behind one registry: ``simulate(crane, case, engine)``.

Three independent models of the same slew (see their modules):

* :mod:`.bullet` (``Engine.PYBULLET``, the answer): the whole crane as a free PyBullet
  multibody on its outrigger pads;
* :mod:`.pendulum` (``Engine.PENDULUM``, a fast second model): a nonlinear spherical
  pendulum on the moving boom tip with a quasi-static ground reaction;
* :mod:`.mujoco` (``Engine.MUJOCO``, a check on the answer): the whole crane as a free
  MuJoCo multibody on its outrigger pads, built separately (optional: ``pip install
  crane-advisor[mujoco]``; without it ``--engine mujoco`` is an InputError saying so).

Their parts: :mod:`.pendulum_single`, :mod:`.pendulum_double` and :mod:`.pendulum_springs` (the
reduced-order engine's numba kernels; the last its carrier on elastic ground),
:mod:`.mujoco_model` (the MJCF), :mod:`.shared` (what the two whole-crane engines share: the
slewing body's inertia, the load's size, their trace),
:mod:`.springs` (elastic ground's pads in them) and :mod:`.pybullet_loader` (pybullet,
imported without its banner).

With a rigging length (``hoist.rigging_length``) every engine hangs the hook block and
the payload as two point masses on two rigid massless links (the rope from the boom tip
to the hook, the rigging from the hook to the payload), without damping: two ball joints
in PyBullet and MuJoCo, a double spherical pendulum in the reduced-order engine.

**Out of level** (the crane's :attr:`~crane_advisor.statics.crane.Crane.slope`) every engine
keeps the pad plane as its ground and tilts gravity, toward one fall line: the slope's own, or
out across the tipping line the same slew comes closest to on level ground
(:func:`.pendulum.simulated_fall_line`); on level ground every engine runs as it did, byte for
byte.

Engine modules are imported only when used, so the reduced-order engine and every
light command run where pybullet cannot be imported, and everything but the MuJoCo
engine runs without mujoco.

**Verdicts near their threshold are refined** (:func:`run_refined`): a slew whose
stability margin came within :data:`REFINE_MARGIN` of a verdict's threshold (0 for
lift-off and tip-over; the advice's reserve: ``SlewCase.thresholds``) is simulated again at
1/:data:`REFINE_FACTOR` of its time step, and that answer is kept (``refined``). One that
cannot be (the finer run would exceed the step budget) is ``unresolved``: no verdict,
never safe.

The layer imports :mod:`crane_advisor.core`, :mod:`crane_advisor.statics` and
:mod:`crane_advisor.dynamics`; the simulators themselves (pybullet, mujoco) load on first use.
"""

from __future__ import annotations

import importlib
from enum import StrEnum
from types import TracebackType
from typing import TYPE_CHECKING, Protocol

from crane_advisor.core.errors import InputError

if TYPE_CHECKING:
    from crane_advisor.dynamics.case import SlewCase
    from crane_advisor.dynamics.result import SlewResult
    from crane_advisor.statics.crane import Crane

__all__ = ["Engine", "Simulator", "REFINE_MARGIN", "REFINE_FACTOR", "near_threshold", "open_simulator", "run_refined",
           "simulate", "fall_line"]

#: Stability-margin band around a verdict's threshold in which the verdict is re-run at a
#: finer step. On 96 lab-crane slews (two booms, five radii, 0.3-1.5 x the drive max,
#: unshaped and shaped) going from 1/240 s to 1/960 s changed the PyBullet minimum margin
#: by at most 0.13 (95th percentile 0.018; the reduced-order engine: 0.013), and the only
#: verdict that changed (a lift-off) had a margin of 0.05 at the coarse step: 0.15 covers
#: the largest change seen.
REFINE_MARGIN = 0.15
#: The refined run's step is the case's step divided by this.
REFINE_FACTOR = 4


class Engine(StrEnum):
    """The simulation engines."""

    PYBULLET = "pybullet"
    PENDULUM = "pendulum"
    MUJOCO = "mujoco"

    @property
    def description(self) -> str:
        """One line on what the engine models."""
        return _TITLES[self]


_TITLES = {
    Engine.PYBULLET: "PyBullet: the whole crane on its outrigger pads",
    Engine.PENDULUM: "pendulum: reduced-order model (rigid crane, spherical pendulum load)",
    Engine.MUJOCO: "MuJoCo: the whole crane on its outrigger pads (a second rigid-body engine)",
}
_MODULES = {Engine.PYBULLET: "bullet", Engine.PENDULUM: "pendulum", Engine.MUJOCO: "mujoco"}


class Simulator(Protocol):
    """An open engine: runs slews, one after another, until closed."""

    def run(self, crane: "Crane", case: "SlewCase", keep_trace: bool = False) -> "SlewResult":
        """Simulate one slew.

        Parameters
        ----------
        crane : Crane
            The crane, built once from its spec.
        case : SlewCase
            The slew.
        keep_trace : bool
            Keep the time histories in the result.

        Returns
        -------
        SlewResult
        """
        ...

    def close(self) -> None:
        """Release the engine's resources."""
        ...

    def __enter__(self) -> "Simulator": ...

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 traceback: TracebackType | None) -> None: ...


def open_simulator(engine: Engine | str, gui: bool = False) -> Simulator:
    """An open simulator of ``engine`` (a PyBullet client, or the reduced-order model).

    Parameters
    ----------
    engine : Engine or str
        The simulation engine.
    gui : bool
        Show PyBullet's GUI (needs a display; PyBullet only).

    Returns
    -------
    Simulator
        Use it as a context manager, or call ``close()``.
    """
    module = importlib.import_module(f".{_MODULES[Engine(engine)]}", __name__)
    simulator: Simulator = module.open_simulator(gui=gui)
    return simulator


def near_threshold(result: "SlewResult", thresholds: tuple[float, ...] = (0.0,),
                   band: float = REFINE_MARGIN) -> bool:
    """Whether ``result``'s minimum stability margin lies within ``band`` of a threshold
    (or below the lowest one: a lift-off or tip-over decided by the step).

    Parameters
    ----------
    result : SlewResult
        One simulated slew.
    thresholds : tuple of float
        Margins at which a verdict changes (0: lift-off and tip-over; a lift's reserve).
    band : float
        Half-width of the band.

    Returns
    -------
    bool
    """
    margin = result.min_stability_margin
    return margin < min(thresholds) + band or any(abs(margin - t) < band for t in thresholds)


def run_refined(simulator: Simulator, crane: "Crane", case: "SlewCase", keep_trace: bool = False) -> "SlewResult":
    """Simulate ``case``, and again at 1/:data:`REFINE_FACTOR` of the step when the verdict
    is near one of the case's thresholds (:func:`near_threshold`); the finer answer is kept.

    Parameters
    ----------
    simulator : Simulator
        An open engine.
    crane : Crane
        The crane, built once from its spec.
    case : SlewCase
        The slew.
    keep_trace : bool
        Keep the time histories.

    Returns
    -------
    SlewResult
        ``refined`` when re-run; ``unresolved`` when the re-run was impossible (it would
        exceed the step budget or the smallest step): then it has no verdict.
    """
    result = simulator.run(crane, case, keep_trace)
    if not near_threshold(result, case.thresholds):
        return result
    fine = case.with_(time_step_s=result.time_step_s / REFINE_FACTOR)
    try:
        refined = simulator.run(crane, fine, keep_trace)
    except InputError:
        result.unresolved = True
        return result
    refined.refined = True
    return refined


def simulate(crane: "Crane", case: "SlewCase", engine: Engine | str = Engine.PYBULLET,
             keep_trace: bool = False, gui: bool = False, refine: bool = True) -> "SlewResult":
    """Simulate one slew with ``engine``.

    Parameters
    ----------
    crane : Crane
        The crane, built once from its spec.
    case : SlewCase
        The slew.
    engine : Engine or str
        The simulation engine.
    keep_trace : bool
        Keep every time history in the result (``result.trace``).
    gui : bool
        Show PyBullet's GUI.
    refine : bool
        Re-run a verdict near its threshold at a finer step (:func:`run_refined`).

    Returns
    -------
    SlewResult

    Examples
    --------
    >>> from crane_advisor import Crane, load_spec
    >>> from crane_advisor.dynamics.case import SlewCase
    >>> crane = Crane.from_spec(load_spec("crane_specs/lab-crane.yaml"))
    >>> result = simulate(crane, SlewCase(0.9144, 0.7, 0.5, 30.1), Engine.PENDULUM)
    >>> result.tipped
    True
    """
    with open_simulator(engine, gui=gui) as simulator:
        if refine:
            return run_refined(simulator, crane, case, keep_trace)
        return simulator.run(crane, case, keep_trace)


def fall_line(crane: "Crane", case: "SlewCase") -> float | None:
    """The fall line (deg) a whole-crane engine tilts gravity toward for ``case`` on ``crane``
    (:func:`crane_advisor.engines.pendulum.simulated_fall_line`, imported only out of level: a
    level crane's run loads no numba; here, not in :mod:`.shared`, which the reduced-order
    engine's own parts import); None level.

    Parameters
    ----------
    crane : Crane
        The crane on its slope.
    case : SlewCase
        The slew.

    Returns
    -------
    float or None
    """
    if crane.slope.level:
        return None
    from crane_advisor.engines.pendulum import simulated_fall_line

    return simulated_fall_line(crane, case)
