"""Random plausible cranes, for the engine-agreement tests and benchmark.

A crane is drawn at full scale (a 15-60 t class truck or rough-terrain crane) and, for a
lab-scale one, shrunk by a length factor with dynamic similarity (masses with the cube,
torques with the fourth power, speeds with the inverse square root of the factor), so
both scales share one set of plausible proportions.
"""

from __future__ import annotations

import math

import numpy as np

#: Length factor of a lab-scale crane (1:13, as the shipped lab crane).
LAB_FACTOR = 1 / 13


def random_crane(rng: np.random.Generator, lab: bool = False) -> dict:
    """A crane spec (a mapping, as read from YAML) drawn from plausible ranges.

    Parameters
    ----------
    rng : numpy.random.Generator
        The source of randomness.
    lab : bool
        Shrink it to lab scale (1:13).

    Returns
    -------
    dict
    """
    u = rng.uniform
    front, rear, half = u(3.0, 4.5), u(2.5, 4.0), u(2.5, 4.0)
    length = float(u(12.0, 40.0))
    spec = {
        "name": "random crane",
        "carrier": {
            "mass": u(15e3, 40e3),
            "center_of_mass": [u(-0.5, 1.0), 0.0, u(1.0, 1.6)],
            "outriggers": [[front, -half], [front, half], [-rear, half], [-rear, -half]],
        },
        "superstructure": {"mass": u(8e3, 25e3), "center_of_mass": [u(-2.5, -0.5), u(2.0, 3.0)]},
        "boom": {
            "mass": u(3e3, 12e3), "foot": [u(-1.5, -0.5), u(2.4, 3.0)], "lengths": [length],
            "center_of_mass_fraction": u(0.35, 0.5), "elevation_limits": [0, 80],
        },
        "hoist": {"rope_length": u(3.0, 0.6 * length), "hook_mass": u(200.0, 600.0)},
        "slew": {"max_speed": u(4.0, 15.0), "max_torque": u(80e3, 400e3), "inertia": u(1e4, 6e4)},
        "limits": {"turntable_moment": u(1.5e6, 5e6)},
        "chart": {"radii": [4.0]},
        "simulation": {"time_step": 1 / 240},
    }
    if lab:
        _shrink(spec, LAB_FACTOR)
    return spec


def _shrink(spec: dict, k: float) -> None:
    """Scale ``spec`` by the length factor ``k`` with dynamic similarity (Froude scaling)."""
    m3, m4 = k**3, k**4
    spec["carrier"]["mass"] *= m3
    spec["carrier"]["center_of_mass"] = [x * k for x in spec["carrier"]["center_of_mass"]]
    spec["carrier"]["outriggers"] = [[x * k, y * k] for x, y in spec["carrier"]["outriggers"]]
    spec["superstructure"]["mass"] *= m3
    spec["superstructure"]["center_of_mass"] = [x * k for x in spec["superstructure"]["center_of_mass"]]
    boom = spec["boom"]
    boom["mass"] *= m3
    boom["foot"] = [x * k for x in boom["foot"]]
    boom["lengths"] = [x * k for x in boom["lengths"]]
    spec["hoist"]["rope_length"] *= k
    spec["hoist"]["hook_mass"] *= m3
    spec["slew"]["max_speed"] /= math.sqrt(k)  # angular speeds scale with 1/sqrt(k)
    spec["slew"]["max_torque"] *= m4
    spec["slew"]["inertia"] *= k**5
    spec["limits"]["turntable_moment"] *= m4
    spec["chart"]["radii"] = [x * k for x in spec["chart"]["radii"]]
