"""Hand mutations the test suite must kill.

Each row changes one decision of the package (a check disabled, a sign flipped, a
threshold moved, a cache-key field dropped) in a scratch copy of the repository, and
names the tests that must fail when it does: the row is run against those tests only.

    python tests/mutants.py                   # every row
    python tests/mutants.py WORD ...          # the rows whose name has a WORD
    python tests/mutants.py --all-tests ...   # each row against the whole suite instead (slow)
    python tests/mutants.py --list ...        # the rows and their tests, nothing run
    python tests/mutants.py --check ...       # only that every row still matches the code
    python tests/mutants.py ... -- PYTEST-ARGS # e.g. -- --deselect tests/test_x.py::test_known_failure

Before any mutation the tool checks that each row's line is in its file exactly once and
that its tests exist (a row that no longer matches is STALE), then runs the selected rows'
tests once unmutated: a row whose tests fail there is BROKEN. It prints one line per row,
``killed`` (with the first failing test), ``SURVIVED``, ``STALE`` or ``BROKEN``, and exits
non-zero unless every row was killed. Standard library only; it runs the tests with the
repository's ``.venv`` when there is one.

Adding a row: every new decision gets one. Give the exact line as it is (it must occur once
in its file; extend it over two lines with ``\\n`` where it does not), the line mutated, and
the tests that kill it (files or node ids, as few as do); ``python tests/mutants.py WORD``
must say ``killed``. ``tests/test_mutants.py`` keeps the table in step with the code.
"""

from __future__ import annotations

import argparse
import os
import queue
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

SRC = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Mutant:
    """One hand mutation: ``line`` of ``file`` (exactly as it is, once in the file) becomes
    ``mutated``; each of ``tests`` (a test file or node id, relative to the repository) is
    run, and one of them must fail."""

    name: str
    file: str
    line: str
    mutated: str
    tests: tuple[str, ...]


def M(name: str, file: str, line: str, mutated: str, *tests: str) -> Mutant:  # noqa: N802 - a table row
    return Mutant(name, file, line, mutated, tests)


KEY = '{"spec": spec_digest, "engine": engine, "code": version, "case": case}'
STAB, CHART, READ, RATE = ("crane_advisor/statics/" + f for f in ("stability.py", "chart.py", "chart_reading.py",
                                                                  "rating.py"))
WIND, CACHE, REST = ("crane_advisor/statics/wind.py", "crane_advisor/envelope/cache.py",
                     "crane_advisor/dynamics/rest_bound.py")
CHECK, STATIC, SPEEDS, REQUEST = ("crane_advisor/lift/" + f for f in ("check.py", "static_checks.py", "speeds.py",
                                                                       "request.py"))
T_CHART, T_READ, T_CACHE, T_VERDICTS = ("tests/test_chart.py", "tests/test_chart_reading.py", "tests/test_cache.py",
                                        "tests/test_verdicts.py")
T_LIFT, T_ADVICE, T_WIND, T_REST = ("tests/test_lift.py", "tests/test_lift_advice.py", "tests/test_wind_profile.py",
                                    "tests/test_rest_bound.py")
T_DECIDE, T_SIDE = "tests/test_lift_decisions.py", "tests/test_side_load.py"
OUTCOME = "crane_advisor/dynamics/outcome.py"
KEEPS = "    return result.outcome is Outcome.OK and result.min_stability_margin >= reserve"
CALIB, CELLS, VALUES = ("crane_advisor/calibrate/" + f for f in ("calibration.py", "cells.py", "values.py"))
TYPOS, PUBLISHED = "crane_advisor/crane_spec/typo_rules.py", "crane_advisor/crane_spec/published.py"
CAL, CHARTS = "tests/test_calibrate.py::", "tests/test_calibrate_charts.py::"

MUTANTS = [
    # ---------------------------------------------------------------- the chart
    M("backward-stability check disabled", STAB, "    if np.any(unloaded <= 0):", "    if False:", T_CHART),
    M("hook-mass deduction sign", CHART, "net_load_kg=rated - deductions,", "net_load_kg=rated + deductions,",
      T_CHART),
    M("tipping fraction fixed at 0.85", "crane_advisor/crane_spec/rules.py",
      "    return tipping_fraction * tipping_load", "    return 0.85 * tipping_load", T_CHART, "tests/test_spec.py"),
    M("turntable-exceeded check disabled", CHART, "    if turntable < hook:", "    if False:", T_CHART),
    M("chart letter: every structural limit marked T", CHART,
      'return _SOURCES[self.structural_source or "turntable"]', "return Limit.TURNTABLE", T_CHART),
    M("chart letter: stability marked H", CHART, "            return Limit.STABILITY\n",
      "            return Limit.HOIST\n", T_CHART),
    M("chart: no-capacity-beyond-the-hook-block check disabled", CHART, "    if rated <= deductions:",
      "    if False:", T_DECIDE + "::test_a_hook_block_heavier_than_the_rating_leaves_no_capacity"),
    # --------------------------------------------------------------- the rating
    M("rating: the largest bracketing listed rating", READ,
      "    governing = min(cells, key=lambda c: (c.rating_kg, order[c.radius_side], order[c.boom_side]))",
      "    governing = max(cells, key=lambda c: (c.rating_kg, order[c.radius_side], order[c.boom_side]))",
      T_READ + "::test_reading_is_the_smallest_bracketing_listed_rating"),
    M("rating: the published chart no ceiling", RATE,
      "        readings.append(read_chart(published_ceiling(crane), boom_length, radius, PUBLISHED_CHART,"
      " interpolate))",
      "        pass", T_READ + "::test_the_published_chart_is_the_ceiling_and_its_blanks_are_blank",
      T_READ + "::test_lifts_between_chart_radii_are_refused_above_the_rule"),
    M("lift: an uncalibrated spec checked without --uncalibrated", CHECK,
      "    if crane.provenance.kind is RatingsSource.UNCALIBRATED and not uncalibrated:", "    if False:",
      T_READ + "::test_an_uncalibrated_spec_is_refused_unless_asked_for"),
    # ------------------------------------------------------------ the lift: static
    M("lift: rigging dropped from the gross load", CHECK,
      "    hanging = request.load_kg + request.rigging_kg + crane.hook_mass",
      "    hanging = request.load_kg + crane.hook_mass",
      T_DECIDE + "::test_the_gross_load_is_load_rigging_and_hook_block_against_the_rating"),
    M("lift: hook block dropped from the gross load", CHECK,
      "    hanging = request.load_kg + request.rigging_kg + crane.hook_mass",
      "    hanging = request.load_kg + request.rigging_kg",
      T_DECIDE + "::test_the_gross_load_is_load_rigging_and_hook_block_against_the_rating"),
    M("lift: 4 % slack on the above-chart check", CHECK, "        if gross > rated + RATING_TOL_KG:",
      "        if gross > 1.04 * rated + RATING_TOL_KG:",
      T_DECIDE + "::test_the_gross_load_is_load_rigging_and_hook_block_against_the_rating"),
    M("lift: a kilogram of slack on the above-chart check", CHECK, "        if gross > rated + RATING_TOL_KG:",
      "        if gross > rated + 1.0:", T_DECIDE + "::test_the_rating_is_kept_to_the_gram"),
    M("lift: tips-at-rest refusal disabled", CHECK, "    if tips_at is not None:", "    if False:",
      T_DECIDE + "::test_a_load_that_tips_the_crane_at_rest_in_the_sector_is_refused"),
    M("lift: tipping at rest never found", STATIC, "    inside = crane.polygon.margin(cog) >= 0",
      "    inside = crane.polygon.margin(cog) > -np.inf",
      T_DECIDE + "::test_a_load_that_tips_the_crane_at_rest_in_the_sector_is_refused"),
    M("lift: load clearance over the ground not kept", CHECK, "    if tip - hanging >= GROUND_CLEARANCE * hanging:",
      "    if tip - hanging >= 0:",
      T_DECIDE + "::test_the_load_must_hang_clear_of_the_ground_on_the_lifts_rope_and_at_the_end_of_a_hoist"),
    M("lift: pad load at the sector's first angle", STATIC, "        k = int(np.argmax(high[:, i]))",
      "        k = 0", T_DECIDE + "::test_each_pad_reports_its_largest_and_smallest_reaction_over_the_sector"),
    M("lift: telescopic boom's pads on the first listed boom only", STATIC,
      "    high, low = reactions.max(axis=0), reactions.min(axis=0)", "    high, low = reactions[0], reactions[0]",
      T_DECIDE + "::test_a_telescopic_boom_loads_the_pads_as_the_worse_of_its_two_listed_booms"),
    M("lift: mats pressure allowed up to 1.5x the soil's", STATIC, "pressure <= request.soil.allowable_pa",
      "pressure <= 1.5 * request.soil.allowable_pa",
      T_DECIDE + "::test_the_mats_pressure_is_refused_above_the_soils_allowable"),
    # -------------------------------------------------------------- the wind
    M("permissible wind not capped", WIND, "return chart_wind_m_s * min(1.0, math.sqrt(ratio))",
      "return chart_wind_m_s * math.sqrt(ratio)", T_LIFT + "::test_permissible_wind_formula", T_WIND),
    M("wind: 10 % slack on the wind check", STATIC,
      "    ok = None if gust is None else gust <= permissible * (1 + 1e-12)",
      "    ok = None if gust is None else gust <= permissible * 1.1",
      T_WIND + "::test_the_permissible_wind_is_refused_on_either_side"),
    M("wind: a refused wind not a reason", CHECK, "    if wind.ok is False:", "    if False:",
      T_WIND + "::test_the_permissible_wind_is_refused_on_either_side"),
    M("wind: the mean at 10 m compared as the gust", STATIC,
      "    gust = request.wind_m_s if mean is None else gust_at_height(tip, mean_10m_m_s=mean)",
      "    gust = request.wind_m_s if mean is None else mean",
      T_WIND + "::test_the_gust_at_the_tip_is_what_the_chart_is_compared_with"),
    M("wind: the force of the gust at the tip, not at the load", STATIC,
      "    force = 0.0 if at_load is None else wind_force(at_load, area, cw)",
      "    force = 0.0 if at_load is None else wind_force(gust, area, cw)",
      T_WIND + "::test_the_gust_at_the_tip_is_what_the_chart_is_compared_with"),
    # ------------------------------------------------------------ the lift: advice
    M("lift advice ignores the reserve", SPEEDS, KEEPS, "    return result.outcome is Outcome.OK",
      T_LIFT + "::test_a_higher_reserve_never_recommends_more",
      T_DECIDE + "::test_the_advice_keeps_the_reserve_at_or_above_it"),
    M("lift advice: the reserve kept strictly above", SPEEDS, KEEPS, KEEPS.replace(">=", ">"),
      T_DECIDE + "::test_the_advice_keeps_the_reserve_at_or_above_it"),
    M("outcome: a lifted side not a failure", OUTCOME, "    if lifted:\n        return Outcome.LIFTED",
      "    if False:\n        return Outcome.LIFTED",
      T_DECIDE + "::test_the_outcome_of_a_slew_is_the_first_that_applies", T_VERDICTS),
    M("outcome: the reserve never lost", OUTCOME, "    if reserve is not None and not min_margin >= reserve:",
      "    if False:", T_DECIDE + "::test_the_outcome_of_a_slew_is_the_first_that_applies"),
    M("lift advice accepts a lifted side", SPEEDS, KEEPS,
      KEEPS.replace("is Outcome.OK", "in (Outcome.OK, Outcome.LIFTED)"),
      T_DECIDE + "::test_the_advice_refuses_every_failed_outcome"),
    M("envelope verdict with a reserve accepts a lifted side", "crane_advisor/envelope/work.py",
      "    return record.outcome is Outcome.OK if reserve is not None else record.outcome in SEED_ACCEPTS",
      "    return record.outcome in SEED_ACCEPTS",
      T_DECIDE + "::test_the_envelopes_verdict_refuses_every_failed_outcome"),
    M("lift advice: the recommended speed not re-checked", SPEEDS, "        if not advised(at):",
      "        if False:", T_DECIDE + "::test_the_recommended_speed_is_re_checked_at_the_drive_max"),
    M("lift advice: recommended above the drive max", SPEEDS,
      "    recommended = drive_max if safe_v >= drive_max else safe_v", "    recommended = safe_v",
      T_DECIDE + "::test_the_recommended_speed_is_re_checked_at_the_drive_max"),
    M("lift advice: joystick percentage rounded to nearest", SPEEDS,
      "return int(math.floor(100.0 * speed_deg_s / drive_max_deg_s + 1e-9))",
      "return int(round(100.0 * speed_deg_s / drive_max_deg_s))",
      T_DECIDE + "::test_the_joystick_percentage_is_rounded_down"),
    M("lift: a reserve of 0 accepted (the seed's tip-over criterion as advice)", "crane_advisor/envelope/settings.py",
      "MIN_RESERVE = 0.1", "MIN_RESERVE = 0.0", T_DECIDE + "::test_a_lift_request_is_checked_at_each_bound"),
    M("lift: no-safe-speed refusal disabled", CHECK, "unshaped.recommended_deg_s) <= 0:",
      "unshaped.recommended_deg_s) < 0:", T_DECIDE + "::test_a_reserve_no_slew_can_keep_is_refused"),
    # -------------------------------------------------------- verdicts, dynamics
    M("tip tilt threshold 0.05 deg", OUTCOME, "TIP_TILT_DEG = 0.25", "TIP_TILT_DEG = 0.05", T_VERDICTS),
    M("lift-off distance x100", OUTCOME, "LIFT_OFF_M = 1e-4", "LIFT_OFF_M = 1e-2", T_VERDICTS),
    M("lift-off: the static margin's fraction ignored", "crane_advisor/dynamics/steps.py",
      "    lifted = np.nonzero((margin <= LIFT_OFF_M) | (stability <= LIFT_OFF_FRACTION))[0]",
      "    lifted = np.nonzero((margin <= LIFT_OFF_M) | (stability <= 0 * LIFT_OFF_FRACTION))[0]",
      T_VERDICTS + "::test_a_full_scale_lift_off_is_seen_through_pybullets_contact_compliance"),
    M("lift-off: the static margin's fraction x100", OUTCOME, "LIFT_OFF_FRACTION = 1e-3", "LIFT_OFF_FRACTION = 1e-1",
      T_VERDICTS + "::test_a_full_scale_lift_off_is_seen_through_pybullets_contact_compliance"),
    M("rocking: the load at the tip's height inside the line (a plumb rope)",
      "crane_advisor/engines/pendulum_single.py",
      "            i_e += load * d_u * d_u", "            i_e += load * h_tip * h_tip",
      "tests/test_engine_agreement.py::test_the_rocking_carrier_moves_the_boom_tip_under_the_load"),
    M("rocking: the boom tip stands still under the load", "crane_advisor/engines/pendulum_single.py",
      "    out = height * phi\n", "    out = 0.0 * height * phi\n",
      "tests/test_engine_agreement.py::test_the_rocking_carrier_moves_the_boom_tip_under_the_load",
      "tests/test_engine_agreement.py::test_the_tall_rough_terrain_crane_rocks_and_lands_in_both_engines"),
    M("ground: the mat's own weight left out of the sector's pad pressures", "crane_advisor/lift/static_checks.py",
      "request.mat.ground_pressure(reaction, crane.gravity)", "request.mat.ground_pressure(reaction, 0.0)",
      "tests/test_lift.py::test_the_lift_reports_each_pads_largest_reaction_and_its_pressure"),
    M("ground: the mat's own weight left out of the dynamic ground check", "crane_advisor/lift/ground.py",
      "    pressure = request.mat.ground_pressure(ground.reaction_n, gravity)",
      "    pressure = request.mat.ground_pressure(ground.reaction_n, 0.0)",
      T_DECIDE + "::test_the_mats_are_checked_with_the_larger_of_the_static_and_dynamic_reaction"),
    M("ground: the needed mat's own weight left out", "crane_advisor/statics/ground.py",
      "    net = soil.allowable_pa - MAT_AREAL_MASS * gravity", "    net = soil.allowable_pa",
      T_DECIDE + "::test_the_mats_pressure_is_refused_above_the_soils_allowable"),
    M("critical: an unrated load not critical", "crane_advisor/lift/plan_check.py",
      "    if utilisation is None:  # not rated here", "    if False:  # not rated here",
      "tests/test_plan_document.py::test_critical_lift_mark_from_75_percent"),
    M("imperial chart: a first row rounded down to an unrated radius", "crane_advisor/report/chart_text.py",
      'text, printed = printed_radius(radius, units, "listed")', 'text, printed = printed_radius(radius, units)',
      "tests/test_chart_reading.py::test_imperial_rows_never_print_a_rating_above_the_one_at_the_printed_radius"),
    M("elastic ground out of level accepted", "crane_advisor/dynamics/model.py",
      "    if crane.ground is not None and not crane.slope.level:", "    if False:",
      "tests/test_elastic_ground.py::test_elastic_ground_out_of_level_is_refused"),
    M("PyBullet's pad damping given as asked (its implicit spring's own not taken off)",
      "crane_advisor/engines/springs.py", "    return max(damping - stiffness * dt, 1e-3 * damping)",
      "    return damping", "tests/test_elastic_ground.py::test_bullet_contact_is_the_damped_spring"),
    M("the reduced-order carrier on its springs without the P-delta", "crane_advisor/engines/pendulum_springs.py",
      "        f1 = b1 + u * (body[38] - b1) + ramp * q1", "        f1 = b1 + u * (body[38] - b1)",
      "tests/test_elastic_ground.py::test_the_reduced_order_carrier_rocks_as_the_closed_form"),
    M("no refinement near a threshold", "crane_advisor/engines/__init__.py",
      "    if not near_threshold(result, case.thresholds):", "    if True:", "tests/test_refinement.py"),
    M("wind lean inward", "crane_advisor/dynamics/model.py",
      "return math.atan2(self.wind_force, self.load * self.crane",
      "return -math.atan2(self.wind_force, self.load * self.crane",
      T_LIFT + "::test_wind_leans_the_load_to_its_equilibrium_in_both_engines",
      T_LIFT + "::test_both_engines_agree_on_a_slew_in_the_wind"),
    M("ramp ignored by the reduced-order drive", "crane_advisor/engines/pendulum_single.py",
      "    tau_rope = qx * fy - qy * fx + arm * (ca * gy - sa * gx) + rock_torque\n"
      "    target = omega + min(max(rate - omega, -ramp_step), ramp_step)",
      "    tau_rope = qx * fy - qy * fx + arm * (ca * gy - sa * gx) + rock_torque\n    target = rate",
      "tests/test_ramps.py"),
    M("ramp ignored by the reduced-order drive, rigged load", "crane_advisor/engines/pendulum_double.py",
      "                + rock_torque)\n    target = omega + min(",
      "                + rock_torque)\n    target = rate + 0 * min(",
      "tests/test_ramps.py"),
    M("the reduced-order drive meets no load through the rope", "crane_advisor/engines/pendulum_single.py",
      "    felt = inertia + load * across * across", "    felt = inertia",
      "tests/test_drive_momentum.py::test_a_saturated_drive_changes_the_slew_momentum_by_its_torque_alone"),
    M("the reduced-order drive meets no rigged load through the rope", "crane_advisor/engines/pendulum_double.py",
      "    felt = inertia - (unit - mu1) * (qx * (y[1] - qy) - qy * (y[0] - qx))", "    felt = inertia",
      "tests/test_drive_momentum.py::test_a_saturated_drive_changes_the_rigged_loads_momentum_by_its_torque_alone"),
    # ------------------------------------------------------- the early stop's bound
    M("rest bound ignores the rope's sideways pull", REST,
      "sideways = np.maximum(np.abs(t_lo), np.abs(t_hi))[:, None] * across", "sideways = 0.0 * across",
      T_REST + "::test_floor_lies_below_the_free_swing_integrated_apart"),
    M("rest bound trusts any drive to hold the boom", REST,
      "if float(t_hi[0]) * min(math.sin(theta_max), reach[-1] / rope) * pose.tip_r >= model.max_torque:",
      "if False:", T_REST + "::test_the_drive_that_cannot_hold_the_boom_gives_no_floor"),
    M("rest bound without Airy's precession", REST, "+ axes[0] * turn) + held)", "+ 0 * turn) + held)",
      T_REST + "::test_reach_covers_the_precessing_ellipse"),
    M("early stop before the target is reached", REST,
      "or step < self.next_step or off_target > math.radians(TARGET_TOL_DEG)", "or step < self.next_step",
      T_REST + "::test_an_early_stop_waits_for_the_command_the_target_and_the_stopped_boom"),
    M("early stop without its allowance", REST, "ALLOWANCE = 0.05", "ALLOWANCE = 0.0",
      T_REST + "::test_the_allowance_is_five_hundredths_of_the_static_margin"),
    M("early stop without its own margin check", REST, "        if not margin >= self.needed:", "        if False:",
      T_REST + "::test_an_early_stop_needs_the_margin_now_above_the_needed"),
    M("early stop on a floor 10 % below the needed", REST, "        return self.floor >= self.needed",
      "        return self.floor >= 0.9 * self.needed",
      T_REST + "::test_an_early_stop_needs_the_floor_at_or_above_the_needed"),
    # -------------------------------------------------------------- calibrate
    M("calibrate residual bound at 20 %", CELLS, "MAX_RESIDUAL = 0.10", "MAX_RESIDUAL = 0.20",
      CAL + "test_the_residual_bound_itself", CAL + "test_a_fit_above_the_residual_bound_fails_naming_the_cells"),
    M("calibrate residual bound not checked", CELLS, "    worst = residual_failures(report, bound)",
      "    worst: list[CalibratedCell] = []",
      CAL + "test_a_fit_above_the_residual_bound_fails_naming_the_cells", CAL + "test_the_residual_bound_itself"),
    M("calibrate typo rule beyond-maximum off", TYPOS, "            if k > top and rise > _RATIO_TOL:",
      "            if False:",
      CHARTS + "test_beyond_maximum_rule_at_its_threshold"),
    M("calibrate typo rule beyond-maximum lets 2 % rises by", TYPOS,
      "            if k > top and rise > _RATIO_TOL:", "            if k > top and rise > 0.02:",
      CHARTS + "test_beyond_maximum_rule_at_its_threshold"),
    M("calibrate typo rule rise off", TYPOS,
      "            elif k <= top and rise > RISE_LIMIT * (1 + _RATIO_TOL):", "            elif False:",
      CHARTS + "test_rise_rule_at_its_threshold"),
    M("calibrate typo rule rise limit 30 %", TYPOS, "RISE_LIMIT = 0.15", "RISE_LIMIT = 0.30",
      CHARTS + "test_the_thresholds_are_the_documented_ones", CHARTS + "test_rise_rule_at_its_threshold"),
    M("calibrate typo rule rise limit 10 %", TYPOS, "RISE_LIMIT = 0.15", "RISE_LIMIT = 0.10",
      CHARTS + "test_the_thresholds_are_the_documented_ones", CHARTS + "test_rise_rule_at_its_threshold"),
    M("calibrate typo rule boom-length limit 40 %", TYPOS, "BOOM_STEP_LIMIT = 0.15", "BOOM_STEP_LIMIT = 0.40",
      CHARTS + "test_the_thresholds_are_the_documented_ones", CHARTS + "test_boom_length_rule_above_at_its_threshold"),
    M("calibrate typo rule boom-length limit 8 %", TYPOS, "BOOM_STEP_LIMIT = 0.15", "BOOM_STEP_LIMIT = 0.08",
      CHARTS + "test_the_thresholds_are_the_documented_ones", CHARTS + "test_boom_length_rule_above_at_its_threshold"),
    M("calibrate typo rule boom-length ignores dips", TYPOS,
      "            ratio = above if above > 0 else below if below < 0 else 0.0",
      "            ratio = above if above > 0 else 0.0",
      CHARTS + "test_boom_length_rule_below_at_its_threshold"),
    M("calibrate typo check skipped", CALIB, "    waived = check_regular(chart, accept)", "    waived = []",
      CHARTS + "test_the_ltm_typos_are_refused_naming_file_line_and_column"),
    M("calibrate typo check waives every break", TYPOS,
      "    breaks = [item for item in found if not waived(item)]", "    breaks: list[Irregularity] = []",
      CHARTS + "test_the_ltm_typos_are_refused_naming_file_line_and_column"),
    M("calibrate sha256 of the published chart not checked", PUBLISHED, "    if chart.sha256 != ref.sha256:",
      "    if False:",
      T_READ + "::test_a_changed_published_chart_is_refused_when_the_spec_is_loaded",
      CAL + "test_a_changed_chart_is_refused_when_the_spec_is_loaded"),
    M("calibrate at-bound not reported", VALUES, "            if at_bound(name, v, low, high):",
      "            if False:",
      CAL + "test_a_value_at_its_bound_is_reported",
      CAL + "test_bound_notes_per_length_and_for_a_boom_mass_that_does_not_rise"),
    M("calibrate at-bound never true", VALUES, "    return bool(value - low < near or high - value < near)",
      "    return False",
      CAL + "test_a_value_at_its_bound_is_reported",
      CAL + "test_bound_notes_per_length_and_for_a_boom_mass_that_does_not_rise"),
    M("calibrate at-bound of a boom mass that does not rise not reported", VALUES,
      "                if value[k + 1] <= value[k] * 1.001:", "                if False:",
      CAL + "test_bound_notes_per_length_and_for_a_boom_mass_that_does_not_rise"),
    M("calibrate hold-out not run", CALIB, "    held, how, held_values = held_out(",
      "    held, how, held_values = (), \"\", {}\n    held_out(",
      CAL + "test_ltm_hold_out"),
    M("calibrate one cell per fitted value enough", CALIB, "CELLS_PER_VALUE = 2", "CELLS_PER_VALUE = 1",
      CAL + "test_a_one_row_chart_is_too_few_cells"),
    M("calibrate plausibility: a falling boom mass passes", VALUES,
      "                if value[k + 1] < value[k] - 2 * slack:", "                if False:",
      CAL + "test_an_implausible_fitted_value_is_refused_naming_the_field"),
    M("calibrate plausibility: boom mass band x100", "crane_advisor/calibrate/params.py",
      "BOOM_MASS_BAND = (0.5, 2.0)", "BOOM_MASS_BAND = (0.01, 100.0)",
      CAL + "test_an_implausible_fitted_value_is_refused_naming_the_field",
      CAL + "test_the_boom_mass_bounds_hold_in_the_fit"),
    # ------------------------------------------------ boom side load, ground, allowance
    M("side load: the boom's own inertia left out", "crane_advisor/dynamics/steps.py",
      "    side = model.pose.mass * factor * acceleration - steps.rope_side_force",
      "    side = -steps.rope_side_force", T_SIDE + "::test_a_constant_acceleration_from_rest_doubles_the_loads_pull"),
    M("side load: the boom's inertia against the rope's pull", "crane_advisor/dynamics/steps.py",
      "    side = model.pose.mass * factor * acceleration - steps.rope_side_force",
      "    side = model.pose.mass * factor * acceleration + steps.rope_side_force",
      T_SIDE + "::test_a_constant_acceleration_from_rest_doubles_the_loads_pull"),
    M("side load: the boom a uniform rod whatever its centre of mass", "crane_advisor/dynamics/steps.py",
      "    c = pose.com_fraction\n", "    c = 0.5\n", T_SIDE + "::test_the_boom_term_is_a_rod_about_its_root"),
    M("side load: the larger bracketing length's limit", "crane_advisor/crane_spec/sections.py",
      "        return min(below[-1:] + above[:1])", "        return max(below[-1:] + above[:1])",
      T_SIDE + "::test_the_spec_field_reads_a_value_or_a_table_by_boom_length"),
    M("side load: the limit ignored by the lift's advice", SPEEDS,
      "    return keeps_reserve(result, reserve + ENGINE_ALLOWANCE) and within(result.peak_side_load_n, side_limit)",
      "    return keeps_reserve(result, reserve + ENGINE_ALLOWANCE)",
      T_SIDE + "::test_the_advice_keeps_to_the_side_load_limit_on_both_sides"),
    M("side load: a peak at the limit refused", "crane_advisor/dynamics/side_load.py",
      "    return peak_side_load_n <= limit.newtons", "    return peak_side_load_n < 0.995 * limit.newtons",
      T_SIDE + "::test_the_advice_keeps_to_the_side_load_limit_on_both_sides"),
    M("side load: its limit named as the slew's outcome", SPEEDS,
      "    return failure.outcome if failure.outcome.failure else AdviceLimit.SIDE_LOAD", "    return failure.outcome",
      T_SIDE + "::test_a_slew_refused_for_its_side_load_names_side_load"),
    M("side load: the envelope's advice ignores it", "crane_advisor/envelope/work.py",
      "        return is_safe(record, settings.reserve) and (side_limit is None or"
      " record.peak_side_load_n <= side_limit)",
      "        return is_safe(record, settings.reserve)",
      T_SIDE + "::test_an_early_stop_over_the_limit_is_simulated_to_its_end"),
    M("side load: an early stop's bound over the limit decides", "crane_advisor/envelope/work.py",
      "        if side_limit is not None and record.decided_at_s is not None and record.peak_side_load_n > side_limit:",
      "        if False:", T_SIDE + "::test_an_early_stop_over_the_limit_is_simulated_to_its_end"),
    M("side load: the default without the load's doubling", "crane_advisor/dynamics/side_load.py",
      "    return eta * (boom + 2.0 * rated_kg * pose.tip_r)",
      "    return eta * (boom + rated_kg * pose.tip_r)",
      T_SIDE + "::test_the_default_is_the_drives_design_case"),
    M("ground: the dynamic pad reaction never governs", "crane_advisor/lift/outcome.py",
      "        return self.dynamic_n is not None and self.dynamic_n > self.static_n", "        return False",
      T_DECIDE + "::test_the_mats_are_checked_with_the_larger_of_the_static_and_dynamic_reaction"),
    M("ground: a dynamic pressure over the soil not refused", CHECK, "        if ground.ok is False and not over:",
      "        if False:", T_DECIDE + "::test_the_mats_pressure_is_refused_above_the_soils_allowable"),
    M("lift advice: no allowance for the engines' disagreement", "crane_advisor/envelope/settings.py",
      "ENGINE_ALLOWANCE = 0.02",
      "ENGINE_ALLOWANCE = 0.0", T_SIDE + "::test_the_lift_states_its_default_limit"),
    M("envelope advice: no allowance for the engines' disagreement", "crane_advisor/envelope/settings.py",
      "        return (0.0,) if self.reserve is None else (0.0, self.reserve + ENGINE_ALLOWANCE)",
      "        return (0.0,) if self.reserve is None else (0.0, self.reserve)",
      "tests/test_lift_advice.py::test_the_advisory_and_the_card_give_one_speed_for_one_cell"),
    M("lift advice: the allowance not in the reserve kept", SPEEDS,
      "    return keeps_reserve(result, reserve + ENGINE_ALLOWANCE) and within(result.peak_side_load_n, side_limit)",
      "    return keeps_reserve(result, reserve) and within(result.peak_side_load_n, side_limit)",
      T_SIDE + "::test_the_advice_adds_the_engines_allowance_to_its_reserve"),
    # ------------------------------------------------------------------ the cache
    M("cache key forgets the engine", CACHE, KEY, '{"spec": spec_digest, "code": version, "case": case}', T_CACHE),
    M("cache key forgets the spec", CACHE, KEY, '{"engine": engine, "code": version, "case": case}', T_CACHE),
    M("cache key forgets the code version", CACHE, KEY, '{"spec": spec_digest, "engine": engine, "case": case}',
      T_CACHE),
    M("cache key forgets the radius", "crane_advisor/dynamics/case.py", '            "radius_m": self.radius_m,\n', '',
      T_CACHE),
    M("cache key forgets the speed", "crane_advisor/dynamics/case.py", '            "speed_deg_s": self.speed_deg_s,\n',
      '', T_CACHE),
    M("code hash forgets a result module", CACHE, '"cli/", "report/",', '"cli/", "report/", "statics/stability.py",',
      T_CACHE),
    # ---------------------------------------------------------------- the lift file (issue 24)
    M("sling tension with cos instead of sin", "crane_advisor/lift/rigging.py",
      "tension = weight_n / (carrying * math.sin(math.radians(angle_deg)))",
      "tension = weight_n / (carrying * math.cos(math.radians(angle_deg)))", "tests/test_lift_rigging.py"),
    M("four legs on a rigid load: all four carry", "crane_advisor/lift/rigging.py",
      "carrying = n if equalised or n <= 2 else 2", "carrying = n", "tests/test_lift_rigging.py"),
    M("bridle: the centre of gravity not turned below the hook", "crane_advisor/lift/rigging.py",
      "turn = -math.pi / 2 - math.atan2(hang[1], hang[0])", "turn = 0.0", "tests/test_lift_rigging.py"),
    M("parts of line rounded down", "crane_advisor/lift/rigging.py",
      "return max(1, math.ceil(weight_n / line_pull_n - 1e-9))", "return max(1, int(weight_n / line_pull_n))",
      "tests/test_lift_rigging.py"),
    M("path rated at its ends only", "crane_advisor/lift/path.py",
      "    return np.unique(np.concatenate([inside, halves, np.linspace(low, high, steps + 1)]))",
      "    return np.array(sorted({low, high}))", "tests/test_lift_path.py"),
    M("load's clearance without its radius", "crane_advisor/lift/clearance.py",
      "plan = max(0.0, float(_point_box(centre, lo[:2], hi[:2])) - radius)",
      "plan = max(0.0, float(_point_box(centre, lo[:2], hi[:2])))", "tests/test_lift_clearance.py"),
    M("screen: a side-load flip at the margins' threshold excused", "crane_advisor/envelope/screening.py",
      "    return not (at_threshold and same_side and screen.outcome in MARGIN_OUTCOMES",
      "    return not (at_threshold and screen.outcome in MARGIN_OUTCOMES",
      "tests/test_screening.py::test_a_side_load_flip_at_the_margins_threshold_is_a_miss"),
    M("screen: the side load's error not checked", "crane_advisor/envelope/screening.py",
      "    if side_limit_n is not None and (reference.peak_side_load_n - screen.peak_side_load_n",
      "    if False and (reference.peak_side_load_n - screen.peak_side_load_n",
      "tests/test_screening.py::test_a_side_load_flip_at_the_margins_threshold_is_a_miss"),
    M("--no-cache reads the cache all the same", "crane_advisor/cli/options.py",
      "    return None if no_cache else (cache_dir or default_cache_dir())",
      "    return cache_dir or default_cache_dir()", "tests/test_lift_cache.py::test_the_cache_options_of_lift"),
    M("segment to box: the nearest knot instead of the root between", "crane_advisor/lift/clearance.py",
      "        t = ts[k - 1] - slope[k - 1] * (ts[k] - ts[k - 1]) / (slope[k] - slope[k - 1])",
      "        t = ts[k - 1]", "tests/test_lift_clearance.py"),
    M("a kept unit factor not applied", "crane_advisor/core/units.py",
      "    return number * factor  # pint's own conversion of a multiplicative unit, bit for bit",
      "    return number", "tests/test_unit_factors.py"),
    M("kept unit factors read without their digest", "crane_advisor/core/unit_factors.py",
      '        if data["key"] == key and data["digest"] == _factors_digest(key, factors):',
      '        if data["key"] == key:', "tests/test_unit_factors.py"),
    M("OSHA Table A: 10 ft up to 200 kV", "crane_advisor/lift/clearance.py",
      "(50e3, 10 * FT), (200e3, 15 * FT),", "(200e3, 10 * FT),", "tests/test_lift_clearance.py"),
    M("sling angle refusal at 20 deg", "crane_advisor/lift/rigging.py", "REFUSE_ANGLE_DEG = 30.0",
      "REFUSE_ANGLE_DEG = 20.0", "tests/test_lift_file.py::test_a_flat_leg_is_refused_and_a_low_one_warned"),
    M("the reeving not refused", "crane_advisor/lift/plan_check.py", "        if not reeving.ok:",
      "        if False:", "tests/test_lift_file.py::test_the_reeving_takes_the_specs_line_pull"),
    M("an option does not override the file", "crane_advisor/cli/lift_file.py", "            node[path[-1]] = value",
      "            node.setdefault(path[-1], value)", "tests/test_lift_file.py::test_the_options_override_the_file"),
    # ---------------------------------------------------------------- the scan's fine band (issue 25)
    M("the fine band below the first failure not walked", "crane_advisor/envelope/scan.py",
      "    pocket, in_pocket = walk(fine_speeds(failed, max_speed, settings))  # back over the band at half the step",
      "    pocket, in_pocket = walk([])",
      "tests/test_screening.py::test_a_failure_pocket_in_the_fine_band_sets_the_limit_screened_or_not"),
    M("a verdict flip far from the threshold not a miss", "crane_advisor/envelope/screening.py",
      "    at_threshold = all(abs(s.min_stability_margin - threshold) <= tolerance for s in (screen, reference))",
      "    at_threshold = True", "tests/test_screening.py"),
    M("a drive overpowered in one engine only not a miss", "crane_advisor/envelope/screening.py",
      "    return not (at_threshold and same_side and screen.outcome in MARGIN_OUTCOMES\n"
      "                and reference.outcome in MARGIN_OUTCOMES)",
      "    return not (at_threshold and same_side)", "tests/test_screening.py"),
    # ---------------------------------------------------------------- the model's cells kept
    M("a kept cell never read", RATE, "    cell = kept.get((boom_length, radius))", "    cell = None",
      "tests/test_lift_cache.py::test_kept_cells_rate_as_computed_ones_and_a_rerun_rates_no_cell"),
    M("a stored load of the wrong type read as a cell", "crane_advisor/envelope/cell_cache.py",
      "    fine = (all(row[f] is None or type(row[f]) in (float, int) for f in _FLOATS)",
      "    fine = (True", "tests/test_lift_cache.py::test_a_bad_row_of_cells_is_a_miss_reported_once_and_replaced"),
    M("the cells kept under the crane alone, not the code", "crane_advisor/envelope/cell_cache.py",
      '    text = json.dumps({"model_cells": crane.digest, "code": code_version()}, sort_keys=True)',
      '    text = json.dumps({"model_cells": crane.digest}, sort_keys=True)',
      "tests/test_lift_cache.py::test_the_cells_key_follows_the_code_that_rates_them"),
]

IGNORE = shutil.ignore_patterns(".venv", ".git", "__pycache__", "*.egg-info", ".mypy_cache", ".ruff_cache",
                                ".pytest_cache", ".hypothesis", "_build", "advisory-*.pdf")


def stale(row: Mutant, root: Path = SRC) -> str | None:
    """Why ``row`` no longer matches the code under ``root`` (None: it does): its file is
    gone, its line is not in it exactly once, the mutation changes nothing, or a test file
    it names is gone."""
    path = root / row.file
    if not path.is_file():
        return f"{row.file} does not exist"
    count = path.read_text().count(row.line)
    if count != 1:
        return f"its line is in {row.file} {count} times, not once: {row.line.splitlines()[0].strip()!r}"
    if row.line == row.mutated:
        return "the mutated line is the line"
    if not row.tests:
        return "it names no tests"
    for test in row.tests:
        if not (root / test.split("::")[0]).is_file():
            return f"its test file {test.split('::')[0]} does not exist"
    return None


def covers(test: str, node: str) -> bool:
    """Whether the test spec ``test`` (a file or node id) selects the node id ``node``."""
    return node == test or node.startswith((test + "::", test + "["))


def python() -> str:
    """The interpreter that runs the tests: the repository's venv's, else this one."""
    venv = SRC / ".venv" / "bin" / "python"
    return str(venv) if venv.exists() else sys.executable


def pytest(work: Path, cache: Path, tests: list[str], first: bool, timeout: float, numba: Path,
           collect: bool = False, extra: tuple[str, ...] = ()) -> tuple[int | None, list[str], str]:
    """Run pytest in the copy ``work`` on ``tests`` (none: the whole suite, as configured):
    its exit code (None: timed out), the failing node ids' summary lines (or with
    ``collect`` the node ids collected) and its last output line."""
    env = {**os.environ, "PYTHONPATH": str(work), "XDG_CACHE_HOME": str(cache), "PYTHONDONTWRITEBYTECODE": "1",
           "NUMBA_CACHE_DIR": str(numba), "MPLBACKEND": "Agg"}
    args = [python(), "-m", "pytest", "-q", "-rfE", "-p", "no:cacheprovider", *(["-x"] if first else []),
            *(["--collect-only"] if collect else []), *extra, *tests]
    try:
        run = subprocess.run(args, cwd=work, capture_output=True, text=True, env=env, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, [], f"timed out after {timeout:.0f} s"
    lines = run.stdout.splitlines()
    last = lines[-1].strip("= ") if lines else (run.stderr.strip().splitlines() or [""])[-1]
    if collect:
        return run.returncode, [x for x in lines if "::" in x and not x.startswith(("FAILED", "ERROR"))], last
    return run.returncode, [x for x in lines if x.startswith(("FAILED ", "ERROR "))], last


def copy(work: Path) -> Path:
    """A fresh copy of the repository (no venv, git or caches) at ``work``; file times are
    kept, so that numba's cache of an unchanged kernel stays valid."""
    shutil.rmtree(work, ignore_errors=True)
    shutil.copytree(SRC, work, ignore=IGNORE)
    return work


def node_of(line: str) -> str:
    """The node id of a ``FAILED``/``ERROR`` summary line."""
    return line.split(" ", 1)[1].split(" - ", 1)[0].strip()


def run_row(row: Mutant, slot: Path, whole: bool, timeout: float, extra: tuple[str, ...]) -> tuple[str, str, float]:
    """Mutate a fresh copy in ``slot`` and run the row's tests (or the whole suite):
    status, detail and seconds.

    Each slot keeps its own numba cache, valid across its rows: numba checks a kernel's
    file, and a mutated file is written anew. It does not check the files a kernel calls
    into, so a row that mutates a numba module gets a fresh one."""
    start = time.perf_counter()
    work = copy(slot / "repo")
    target = work / row.file
    text = target.read_text()
    target.write_text(text.replace(row.line, row.mutated, 1))
    numba = slot / ("numba-fresh" if "numba" in text else "numba")
    shutil.rmtree(slot / "numba-fresh", ignore_errors=True)
    tests = ["--ignore=tests/test_mutants.py"] if whole else list(row.tests)  # it would see the mutated line
    code, failed, last = pytest(work, slot / "cache", tests, True, timeout, numba, extra=extra)
    shutil.rmtree(slot / "cache", ignore_errors=True)
    seconds = time.perf_counter() - start
    if code is None:
        return "killed", f"{last} (a hang counts: the suite would not pass)", seconds
    if code == 0:
        return "SURVIVED", last, seconds
    return "killed", failed[0] if failed else f"pytest exit {code}: {last}", seconds


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("words", nargs="*", help="run only the rows whose name has one of these words")
    parser.add_argument("--all-tests", action="store_true", help="run each row against the whole suite")
    parser.add_argument("--list", action="store_true", help="list the rows and their tests")
    parser.add_argument("--check", action="store_true", help="only check that the rows still match the code")
    parser.add_argument("-j", "--jobs", type=int, default=1, help="rows run at once (default 1)")
    parser.add_argument("--timeout", type=float, default=1800.0, help="seconds for one row's tests (default 1800)")
    argv = sys.argv[1:] if argv is None else argv
    extra = tuple(argv[argv.index("--") + 1:]) if "--" in argv else ()
    args = parser.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    rows = [r for r in MUTANTS if not args.words or any(w in r.name for w in args.words)]
    if not rows:
        print(f"no row's name has any of {args.words}")
        return 2
    if args.list:
        for row in rows:
            print(f"{row.name}  [{row.file}]  {' '.join(row.tests)}")
        return 0
    width = max(len(r.name) for r in rows)
    bad = 0
    live = []
    for row in rows:
        why = stale(row)
        if why is None:
            live.append(row)
        else:
            bad += 1
            print(f"{'STALE':<8} {row.name:<{width}}  {why}: update its row", flush=True)
    if args.check or not live:
        print(f"{len(rows) - bad} of {len(rows)} rows match the code")
        return 1 if bad else 0
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="mutants-") as tmp:
        slots = [Path(tmp) / f"slot-{k}" for k in range(max(1, args.jobs))]
        wanted = sorted({t for r in live for t in r.tests})
        test_files = sorted({t.split("::")[0] for t in wanted})
        code, nodes, last = pytest(copy(slots[0] / "repo"), slots[0] / "cache", test_files, False, args.timeout,
                                   slots[0] / "numba", collect=True, extra=extra)
        if code != 0:
            print(f"the tests do not collect unmutated (pytest exit {code}: {last}): fix them first")
            return 1
        checked = []
        for row in live:
            missing = [t for t in row.tests if "::" in t and not any(covers(t, n) for n in nodes)]
            if missing:
                bad += 1
                print(f"{'STALE':<8} {row.name:<{width}}  no test {missing[0]}: update its row", flush=True)
            else:
                checked.append(row)
        wanted = sorted({t for r in checked for t in r.tests})
        files = {t for t in wanted if "::" not in t}
        union = [t for t in wanted if t in files or t.split("::")[0] not in files]
        # the unmutated run: the rows' tests (or the whole suite), one share per slot, each warming its numba cache
        shares = [["--ignore=tests/test_mutants.py"]] if args.all_tests else \
            [s for s in (union[k::len(slots)] for k in range(len(slots))) if s]
        what = "the whole suite" if args.all_tests else f"{len(union)} test files and node ids"
        print(f"unmutated: {what} ...", flush=True)

        def baseline(k: int) -> tuple[int | None, list[str], str]:
            work = copy(slots[k] / "repo")
            return pytest(work, slots[k] / "cache", shares[k], False, args.timeout, slots[k] / "numba", extra=extra)

        with ThreadPoolExecutor(len(shares)) as pool:
            runs = list(pool.map(baseline, range(len(shares))))
        print(f"unmutated: {'; '.join(last for _, _, last in runs)} ({time.perf_counter() - start:.0f} s)", flush=True)
        for code, _, last in runs:
            if code not in (0, 1):  # 1: some failed; anything else: no verdict on any row
                print(f"the unmutated run gave no verdict (pytest exit {code}): {last}")
                return 1
        broken = {node_of(x) for _, failed, _ in runs for x in failed}
        runnable = []
        for row in checked:
            fails = sorted(n for n in broken if args.all_tests or any(covers(t, n) for t in row.tests))
            if fails:
                bad += 1
                print(f"{'BROKEN':<8} {row.name:<{width}}  fails unmutated: {fails[0]}", flush=True)
            else:
                runnable.append(row)
        free: queue.Queue[Path] = queue.Queue()
        for slot in slots:
            free.put(slot)

        def task(row: Mutant) -> tuple[str, str, float]:
            slot = free.get()
            try:
                return run_row(row, slot, args.all_tests, args.timeout, extra)
            finally:
                free.put(slot)

        with ThreadPoolExecutor(len(slots)) as pool:
            for row, (status, detail, seconds) in zip(runnable, pool.map(task, runnable)):
                bad += status != "killed"
                print(f"{status:<8} {row.name:<{width}}  {seconds:4.0f} s  {detail}", flush=True)
    print(f"{len(rows)} rows: {len(rows) - bad} killed, {bad} not ({time.perf_counter() - start:.0f} s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
