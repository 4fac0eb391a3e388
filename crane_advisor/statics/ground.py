"""The ground under the outrigger pads: mats, soil classes and bearing pressure.

Each pad's reaction and the mat's own weight spread over the mat (a rigid rectangle: uniform
pressure, ``p = (R + m_mat g) / (w l)``); the pressure must not exceed the ground's allowable bearing
pressure. Named soil classes carry presumed allowable bearing values after BS 8004:1986,
Table 1 (also used by the CPA's *Ground conditions for construction plant*), at the
lower end of each range, and half the stated bound for classes given only as "less
than": a first check for planning. A geotechnical assessment of the site governs.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from crane_advisor.core.errors import InputError
from crane_advisor.core.units import to_unit

__all__ = ["SOIL_CLASSES", "Soil", "Mat", "MAT_AREAL_MASS", "parse_soil", "parse_mat", "needed_mat_area"]

#: The mat's own mass per unit area when none is given, kg/m^2: a 0.15 m (6 in) hardwood
#: crane mat of azobe (ekki), the usual European mat timber, about 1,060 kg/m^3 air-dry
#: (The Wood Database, azobe: 1,060 kg/m^3 at 12 % moisture): 0.15 m x 1,060 kg/m^3 = 159,
#: taken as 160. Steel and composite mats of the same area are of the same order (steel
#: box mats about 150-300 kg/m^2): give the mat's own mass when it is known.
MAT_AREAL_MASS = 160.0

#: Presumed allowable bearing pressure by soil class, Pa (module docstring).
SOIL_CLASSES: dict[str, tuple[float, str]] = {
    # name: (Pa, description); BS 8004:1986 Table 1 ranges: soft clay < 75 kPa, firm 75-150,
    # stiff 150-300, hard 300-600; loose sand < 100, compact > 300; loose gravel < 200,
    # medium dense 200-600, dense > 600
    "soft-clay": (37.5e3, "soft clays and silts, half the BS 8004 bound"),
    "firm-clay": (75e3, "firm clay, lower end of the BS 8004 range"),
    "stiff-clay": (150e3, "stiff clay, lower end of the BS 8004 range"),
    "hard-clay": (300e3, "very stiff boulder clay and hard clay, lower end of the BS 8004 range"),
    "loose-sand": (50e3, "loose sand, half the BS 8004 bound"),
    "compact-sand": (300e3, "compact sand, the BS 8004 bound"),
    "loose-gravel": (100e3, "loose gravel, half the BS 8004 bound"),
    "medium-gravel": (200e3, "medium dense gravel, lower end of the BS 8004 range"),
    "dense-gravel": (600e3, "dense gravel, dense sand and gravel, the BS 8004 bound"),
}


@dataclass(frozen=True)
class Soil:
    """The ground's allowable bearing pressure.

    Attributes
    ----------
    allowable_pa : float
        Pa.
    name : str or None
        The soil class it was taken from (None: given as a pressure).
    description : str or None
        The class in words, with its source.
    """

    allowable_pa: float
    name: str | None = None
    description: str | None = None


@dataclass(frozen=True)
class Mat:
    """A rigid rectangular outrigger mat.

    Attributes
    ----------
    width_m, length_m : float
        m.
    mass_kg : float or None
        The mat's own mass, kg (None: :data:`MAT_AREAL_MASS` x its area, :attr:`own_mass_kg`).
    """

    width_m: float
    length_m: float
    mass_kg: float | None = None

    @property
    def own_mass_kg(self) -> float:
        """The mat's own mass, kg: as given, else :data:`MAT_AREAL_MASS` x the area.

        Examples
        --------
        >>> Mat(1.0, 2.0).own_mass_kg, Mat(1.0, 2.0, 500.0).own_mass_kg
        (320.0, 500.0)
        """
        return MAT_AREAL_MASS * self.area_m2 if self.mass_kg is None else self.mass_kg

    def ground_pressure(self, reaction_n: float, gravity: float) -> float:
        """Uniform ground pressure (Pa) under the mat carrying ``reaction_n`` N and its own
        weight: ``p = (R + m_mat g) / (w l)``.

        Parameters
        ----------
        reaction_n : float
            The pad's reaction, N.
        gravity : float
            m/s^2.

        Returns
        -------
        float
            Pa.

        Examples
        --------
        >>> Mat(1.0, 1.0, 100.0).ground_pressure(99_000.0, 10.0)
        100000.0
        """
        return (reaction_n + self.own_mass_kg * gravity) / self.area_m2

    @property
    def area_m2(self) -> float:
        """m^2."""
        return self.width_m * self.length_m


def parse_soil(text: str) -> Soil:
    """A soil given as a class name (:data:`SOIL_CLASSES`) or an allowable pressure.

    Parameters
    ----------
    text : str
        e.g. ``"stiff-clay"``, ``"200 kPa"``, ``"4000 lbf/ft^2"`` (a bare number is Pa).

    Returns
    -------
    Soil

    Examples
    --------
    >>> parse_soil("firm-clay").allowable_pa
    75000.0
    >>> parse_soil("0.2 MPa").allowable_pa
    200000.0
    """
    key = text.strip().lower().replace("_", "-").replace(" ", "-")
    if key in SOIL_CLASSES:
        value, description = SOIL_CLASSES[key]
        return Soil(value, key, description)
    if not re.match(r"^\s*[-+.\d]", text):
        names = ", ".join(SOIL_CLASSES)
        raise InputError(f"soil: {text[:60]!r} is neither a pressure nor a soil class; the classes: {names}")
    value = to_unit(text, "Pa", "soil")
    if not (math.isfinite(value) and 1e3 <= value <= 1e8):
        raise InputError(f"soil: the allowable pressure must lie in 1 kPa to 100 MPa, got {value:g} Pa")
    return Soil(value)


def parse_mat(text: str) -> Mat:
    """A mat given as ``"W x L"`` (each a length with its unit; bare numbers are m) or
    one length for a square mat.

    Parameters
    ----------
    text : str
        e.g. ``"1.2 m x 1.2 m"``, ``"4 ft x 6 ft"``, ``"1.5"``.

    Returns
    -------
    Mat

    Examples
    --------
    >>> parse_mat("1.2 m x 1.5 m")
    Mat(width_m=1.2, length_m=1.5, mass_kg=None)
    >>> parse_mat("2")
    Mat(width_m=2.0, length_m=2.0, mass_kg=None)
    """
    parts = re.split(r"\s*[x\u00d7*]\s*(?=[-+.\d])", text.strip(), maxsplit=1)
    sides = [to_unit(part, "m", "mat") for part in parts]
    if len(sides) == 1:
        sides *= 2
    for side in sides:
        if not (math.isfinite(side) and 0.05 <= side <= 20.0):
            raise InputError(f"mat: each side must lie in 0.05 m to 20 m, got {side:g} m")
    return Mat(sides[0], sides[1])


def needed_mat_area(reaction_n: float, soil: Soil, gravity: float) -> float:
    """Mat area (m^2) that keeps the pressure of ``reaction_n`` and the mat's own weight
    (:data:`MAT_AREAL_MASS` per m^2) within the soil's allowable: ``A = R / (p - a g)``.

    Parameters
    ----------
    reaction_n : float
        The largest pad reaction, N.
    soil : Soil
        The ground.
    gravity : float
        m/s^2.

    Returns
    -------
    float
        m^2 (infinite where the mat's own weight alone exceeds the allowable).

    Examples
    --------
    >>> round(needed_mat_area(300_000.0, Soil(150e3), 9.81), 4)  # 2 m^2 without the mat's 160 kg/m^2
    2.0211
    """
    net = soil.allowable_pa - MAT_AREAL_MASS * gravity
    return reaction_n / net if net > 0 else math.inf


