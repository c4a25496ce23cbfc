"""The paper's evaluation numbers, to print beside ours (handover.tables, handover.report).

Source: the paper in shared/paper (learning-dexterous-object-handover.tex): Table I (prism, static
giver), Table II (short prism, cylinder, short cylinder, static giver), Table III (all four objects,
moving giver), 100 episodes per cell; Sec. "Distance minimization with dual quaternions" for the
rotation reduction. MATRIX did not learn, so it has no rows.
"""

OUTCOME_COLUMNS = ("success", "indetermination", "total_success", "fail")
"""The paper's Succ., Ind., Total Succ., Fail, in this order in every cell below."""

TABLES = {
    "none": {  # Tables I (prism) and II
        "dq": {"prism": (59, 32, 91, 9), "short_prism": (69, 25, 94, 6), "cylinder": (41, 46, 87, 13),
               "short_cylinder": (55, 35, 90, 10)},
        "euler": {"prism": (17, 66, 83, 17), "short_prism": (32, 60, 92, 8), "cylinder": (8, 76, 84, 16),
                  "short_cylinder": (25, 61, 86, 14)},
    },
    "moving_giver": {  # Table III
        "dq": {"prism": (46, 35, 81, 19), "short_prism": (55, 26, 81, 19), "cylinder": (37, 34, 71, 29),
               "short_cylinder": (12, 65, 77, 23)},
        "euler": {"prism": (11, 67, 78, 22), "short_prism": (21, 51, 72, 28), "cylinder": (12, 65, 77, 23),
                  "short_cylinder": (13, 59, 72, 28)},
    },
}  # fmt: skip
"""[%] perturbation -> reward type -> object -> (Succ., Ind., Total Succ., Fail)."""

ROTATION_REDUCTION = {"dq": 43}
"""[%] mean reduction of the rotation distance from the start pose (Fig. 7); EULER increased it."""
