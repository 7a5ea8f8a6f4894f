"""The paper's result tables (Kolter & Ng, IJRR; hardware), for side-by-side reports.

Keys: (max obstacle height in cm, configuration name as in `experiments/*.toml`).
"""

from __future__ import annotations

# Table 2: success % of 20 runs, by terrain height and controller elements.
TABLE2_SUCCESS: dict[tuple[float, str], float] = {}
for _h, _row in {
    6.4: (100, 100, 100, 100, 100),
    8.0: (100, 60, 95, 95, 55),
    10.5: (95, 25, 55, 75, 35),
    11.7: (95, 0, 75, 85, 35),
}.items():
    for _name, _v in zip(
        ("all", "no_recovery", "no_stabilization", "no_foot_feedback", "none"), _row
    ):
        TABLE2_SUCCESS[(_h, _name)] = float(_v)

# Table 4: cubic spline optimisation vs the older box steps, 10 runs each.
TABLE4: dict[tuple[float, str], dict[str, float]] = {
    (6.4, "cso"): {"success": 100, "speed": 7.02, "speed_ci": 0.10, "track": 1.28, "rec": 0.0},
    (6.4, "box"): {"success": 100, "speed": 5.99, "speed_ci": 0.07, "track": 1.40, "rec": 0.0},
    (10.4, "cso"): {"success": 100, "speed": 6.30, "speed_ci": 0.12, "track": 1.27, "rec": 0.5},
    (10.4, "box"): {"success": 70, "speed": 5.59, "speed_ci": 0.31, "track": 1.55, "rec": 2.22},
}

# Table 6: crossing time (s) on the training (8.0 cm) and test (11.7 cm) boards by the source
# of the cost weights; None where the paper's robot fell. "uniform" is the paper's "no
# learning"; the paper has no row for hand-set weights.
TABLE6_TIME_S: dict[tuple[float, str], float | None] = {
    (8.0, "hal"): 31.03,
    (11.7, "hal"): 33.46,
    (8.0, "footstep-only"): 33.46,
    (11.7, "footstep-only"): 45.70,
    (8.0, "route-only"): None,
    (11.7, "route-only"): None,
    (8.0, "uniform"): 45.70,
    (11.7, "uniform"): None,
}

# Table 7 (Phase II, the static walk alone): speed (cm/s) on each class's test board, 7.8 cm
# obstacles; every class was crossed.
TABLE7_SPEED_CM_S: dict[str, float] = {
    "rocks": 5.6,
    "slope": 6.5,
    "steps": 5.4,
    "modular_rocks": 7.4,
    "barrier": 5.9,
    "modular_logs": 7.2,
    "gap": 5.9,
}
TABLE7_AVERAGE_CM_S = 6.3

# Table 8 (Phase III, the trot and maneuvers where possible): speed (cm/s) and successes of 3
# on each class's test board, obstacles up to 10.8 cm. The optional boards side slope, V-ditch
# and scaled steps were trotted or walked as the gait selector chose.
TABLE8_SPEED_CM_S: dict[str, float] = {
    "gap": 13.1,
    "barrier": 13.2,
    "sloped_rocks": 5.7,
    "modular_rocks": 11.3,
    "logs": 4.8,
    "steps": 6.2,
    "side_slope": 23.7,
    "v_ditch": 16.8,
    "scaled_steps": 6.6,
}
TABLE8_SUCCESSES_OF_3: dict[str, int] = {
    "gap": 3,
    "barrier": 3,
    "sloped_rocks": 3,
    "modular_rocks": 3,
    "logs": 3,
    "steps": 3,
    "side_slope": 2,
    "v_ditch": 3,
    "scaled_steps": 2,
}
TABLE8_AVERAGE_CM_S = 9.7  # of the six required boards

# Sec. 7.2: PGSD learning the front-leg jump up three steps on the real robot.
PGSD_FAILURES_BEFORE_FIRST_SUCCESS = 28
PGSD_FAILURES_UNTIL_CONVERGED = 59
PGSD_SUCCESSES_ONCE_LEARNED = (13, 20)
PGSD_PAPER = (
    "The paper (sec. 7.2), on the real LittleDog jumping up three steps: the first success after "
    f"{PGSD_FAILURES_BEFORE_FIRST_SUCCESS} failures, converged after "
    f"{PGSD_FAILURES_UNTIL_CONVERGED}, then {PGSD_SUCCESSES_ONCE_LEARNED[0]} of "
    f"{PGSD_SUCCESSES_ONCE_LEARNED[1]} immediate successes."
)
