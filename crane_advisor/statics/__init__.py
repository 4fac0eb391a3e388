"""The static model: the crane built once from its spec, its stability at rest, and the load
chart; the wind on a load and the ground under the pads.

Modules
-------
slope
    How far out of level a crane stands (``--slope``, ``--slope-toward``): the pad plane's
    slope and fall line, where its weights act on the pad plane, the level tolerance; the
    gravity in the carrier frame (m/s^2) that the dynamic engines are to take
    (:func:`~crane_advisor.statics.slope.gravity_in_carrier_frame`).
crane
    :class:`~crane_advisor.statics.crane.Crane`: the domain object every model takes
    (support polygon, masses, drive, rope, slope, what the chart rests on and counts).
boom
    The boom's part of it: listed lengths, reach, pose at any cell, tip height, strength.
drive
    The slew drive, and the configuration a crane is built in with its counterweight.
stability
    Moments about the tipping lines (on level ground or a slope): tipping load at the least
    stable slew angle, the rating rule applied, the turntable limit, the pad reactions of a
    rigid carrier.
ceiling
    The published chart as the ceiling of a rating: gross, and on a slope beyond the level
    tolerance reduced by the model's stability ratio; which crane a rating is computed on;
    no stability limit on a slope above the level one.
chart
    The static load chart: rated load per cell (the model capped by the published chart),
    its governing limit, blank cells and why.
chart_reading
    A chart read by the trade's rule: between listed values, the smallest bracketing rating.
rating
    The rating a decision uses anywhere: the model chart and the published chart read by
    the rule, and the model at the radius; what it rests on.
wind
    The wind's force on a load and the permissible wind for it (EN 13000, makers' method).
ground
    Outrigger mats (their own weight too), soil classes and the pressure under a pad.
pads_around
    Each pad's reaction over a full turn at rest, on the slope, its largest and where, and the
    mat's pressure with its own weight.

The layer imports :mod:`crane_advisor.core` and :mod:`crane_advisor.crane_spec`.
"""
