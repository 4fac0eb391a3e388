"""The check of one planned lift: this load, rope, slew sector, wind and ground; what a lift
planner signs and what the operator's cab card says (rendered by :mod:`crane_advisor.report`).

Modules
-------
request
    :class:`~crane_advisor.lift.request.LiftRequest` and the reasons a lift is refused.
outcome
    What the check found: pads, wind, speed limits, the checked
    :class:`~crane_advisor.lift.outcome.Lift`.
static_checks
    Pad reactions over the sector, ground pressure, the wind against the chart's.
speeds
    The dynamic check: the reserve, lift-off and tip-over scans of one command.
check
    :func:`~crane_advisor.lift.check.check_lift`: the whole check.
plan_file, plan_loading, plan_template
    The lift file (YAML): its schema, its reader, the template ``lift --init`` writes.
path
    Pick to set: the hook's path and its rating along the way.
clearance
    The boom, rope and load against every obstacle over the path; power-line approach.
rigging
    Sling leg tensions, the two-leg bridle, parts of line.
plan_check
    The lift file's checks together, and whether the lift is critical.

The layer imports every layer below :mod:`crane_advisor.report` except
:mod:`crane_advisor.trials`: core, crane_spec, shapers, statics, dynamics, engines, envelope.
"""
