# Anomalies of a §9 success (TASK.md §10), shared by handover.evaluate (`thresholds`) and the evaluation while
# training (`eval.thresholds` of conf/train.yaml). Mirrors handover.evaluation.Thresholds.
interpenetration_speed: 0.5  # [m/s] object speed in the giver palm frame while the giver touches it
snatch_speed: 1.0            # [m/s] object world speed while the giver touches it
contact_force: 0.0           # [N] giver-object force above which the giver touches the object
speed_window: 0.1            # [s] both speeds are displacements over this window (whole control steps)
