"""The outcome classifier and the statistics on constructed episodes (TASK.md §10)."""

import numpy as np
import pytest
import torch

from handover.evaluation import (
    EpisodeRecord,
    EpisodeTracker,
    Thresholds,
    classify_episode,
    markdown_table,
    summarize,
    wilson_interval,
)
from handover.kernels import episode as ek

THRESHOLDS = Thresholds(interpenetration_speed=0.5, snatch_speed=1.0)
SUCCESS = ek.OUTCOME_SUCCESS | ek.OUTCOME_GRASPED
NO_GRASP = torch.tensor([-1])  # the env's grasp step before any grasp
AWAY = torch.tensor([False])  # the grasp frame farther from the target than the success distance


def episode(bits: int, **measured) -> EpisodeRecord:
    return EpisodeRecord(world=0, outcome_bits=bits, length=120, **measured)


def test_clean_handover_is_a_success():
    # the object moved with the giver palm (slow in its frame) and was taken at a carrying speed
    record = episode(SUCCESS, max_speed_in_giver_frame=0.05, max_speed_touching_giver=0.3)
    assert classify_episode(record, THRESHOLDS) == "success"


def test_object_through_the_giver_fingers_is_an_indetermination():
    # it left the giver palm at 2 m/s while the giver still touched it, the palm itself being slow
    record = episode(SUCCESS, max_speed_in_giver_frame=2.0, max_speed_touching_giver=0.8)
    assert classify_episode(record, THRESHOLDS) == "indetermination"


def test_unphysical_snatch_is_an_indetermination():
    record = episode(SUCCESS, max_speed_in_giver_frame=0.4, max_speed_touching_giver=3.0)
    assert classify_episode(record, THRESHOLDS) == "indetermination"


def test_contact_buffer_overflow_is_an_indetermination():
    assert classify_episode(episode(SUCCESS, overflow_steps=1), THRESHOLDS) == "indetermination"


@pytest.mark.parametrize("bits", [ek.OUTCOME_DROP, ek.OUTCOME_DROP | ek.OUTCOME_GRASPED, ek.OUTCOME_TIMEOUT,
                                  ek.OUTCOME_TOOL_LOW, ek.OUTCOME_TOOL_FAST, ek.OUTCOME_RECEIVER_GROUND,
                                  ek.OUTCOME_NONFINITE, 0])
def test_drop_timeout_and_other_endings_are_fails(bits):
    # an anomaly does not turn a fail into anything else
    assert classify_episode(episode(bits, overflow_steps=3, max_speed_touching_giver=5.0), THRESHOLDS) == "fail"


def test_thresholds_are_strict_bounds():
    at = episode(SUCCESS, max_speed_in_giver_frame=0.5, max_speed_touching_giver=1.0)
    assert classify_episode(at, THRESHOLDS) == "success"


def test_wilson_interval_known_values():
    low, high = wilson_interval(91, 100)
    assert low == pytest.approx(0.8377, abs=1e-4) and high == pytest.approx(0.9519, abs=1e-4)
    assert wilson_interval(0, 4)[0] == 0.0 and wilson_interval(4, 4)[1] == 1.0
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_summary_counts_percentages_and_table():
    grasped = ek.OUTCOME_GRASPED
    records = [episode(SUCCESS, episode_return=400.0, discounted_return=40.0, grasp_step=30, return_after_grasp=80.0),
               episode(SUCCESS, overflow_steps=2),
               episode(ek.OUTCOME_DROP), episode(ek.OUTCOME_TIMEOUT), episode(ek.OUTCOME_DROP | grasped),
               episode(ek.OUTCOME_TIMEOUT | grasped), episode(ek.OUTCOME_TOOL_FAST | grasped),
               episode(ek.OUTCOME_TIMEOUT, episode_return=-3.0, discounted_return=-0.5),
               episode(ek.OUTCOME_TIMEOUT, episode_return=1.0, discounted_return=2.0)]  # fmt: skip
    summary = summarize(records, THRESHOLDS)
    counts = {name: row["count"] for name, row in summary["outcomes"].items()}
    assert counts == {"success": 1, "indetermination": 1, "fail": 7, "total_success": 2}
    assert summary["outcomes"]["fail"]["percent"] == pytest.approx(700 / 9)
    assert summary["endings"] == {"success": 1, "indetermination": 1, "drop": 1, "timeout": 3,
                                  "drop_after_grasp": 1, "timeout_after_grasp": 1, "tool_fast": 1}  # fmt: skip
    # the mean over each ending's own episodes (the overflowed success is an indetermination)
    assert summary["mean_return_by_ending"]["success"] == 400.0
    assert summary["mean_return_by_ending"]["indetermination"] == 0.0
    assert summary["mean_return_by_ending"]["timeout"] == pytest.approx(-2.0 / 3)
    assert summary["mean_discounted_return_by_ending"]["success"] == 40.0
    assert summary["mean_discounted_return_by_ending"]["timeout"] == pytest.approx(0.5)
    assert summary["mean_return_after_grasp_by_ending"] == {"success": 80.0}  # the one episode with a grasp
    assert summary["anomalies_of_successes"] == {"interpenetration": 0, "snatch": 0, "overflow": 1}
    assert summary["thresholds"]["snatch_speed"] == 1.0
    table = markdown_table(summary, "t")
    assert "| total_success | 2 | 22.2 |" in table and "snatch_speed = 1.0" in table
    assert "Mean episode return by ending: " in table and "success 400.0" in table and "timeout -0.7" in table
    assert "Mean discounted return by ending: " in table and "success 40.0" in table and "timeout 0.5" in table
    assert "Mean discounted return after the grasp by ending: success 80.0\n" in table


def test_summary_reports_the_successes_speed_quantiles_in_the_giver_frame():
    speeds = np.random.default_rng(0).uniform(0.3, 0.6, size=37)  # some above the 0.5 threshold
    fail = episode(ek.OUTCOME_DROP | ek.OUTCOME_GRASPED, max_speed_in_giver_frame=5.0)
    records = [episode(SUCCESS, max_speed_in_giver_frame=float(v)) for v in speeds] + [fail]
    summary = summarize(records, THRESHOLDS)
    reported = summary["speed_in_giver_frame_of_successes"]
    assert list(reported) == ["median", "p90", "p99", "max"]
    # every §9 success, indeterminations included; the fail's 5 m/s is not one
    np.testing.assert_allclose(list(reported.values()), np.quantile(speeds, [0.5, 0.9, 0.99, 1.0]), rtol=1e-12)
    assert reported["max"] == speeds.max()
    table = markdown_table(summary, "t")
    assert f"of §9 successes [m/s]: median {np.median(speeds):.3f}, p90 " in table
    no_success = summarize([episode(ek.OUTCOME_TIMEOUT, max_speed_in_giver_frame=0.2)], THRESHOLDS)
    assert no_success["speed_in_giver_frame_of_successes"] == {}
    assert "of §9 successes [m/s]: none\n" in markdown_table(no_success, "t")


def test_tracker_measures_speeds_in_the_giver_palm_frame_while_touching():
    from scipy.spatial.transform import Rotation

    dt, n = 0.01, 3
    one_step = Thresholds(speed_window=dt)  # finite differences over one control step
    tracker = EpisodeTracker(torch.ones(n, dtype=torch.int64), dt, one_step, gamma=0.5)
    palm = torch.zeros(n, 7)
    palm[:, 6] = 1.0
    obj = torch.tensor([[0.1, 0.0, 0.0]] * n)
    tracker.start(obj, palm)
    # world 0 turns with the palm (held: 0.1 m/s in the world, 0 in the palm); world 1 slides through the
    # static palm at 1 m/s; world 2 slides as fast but the giver does not touch it
    turned = torch.tensor(Rotation.from_rotvec([0, 0, 0.1 * dt / 0.1]).as_quat(), dtype=torch.float32)
    palm_after, obj_after = palm.clone(), obj.clone()
    palm_after[0, 3:] = turned
    obj_after[0] = torch.tensor(Rotation.from_quat(turned.numpy()).apply([0.1, 0.0, 0.0]))
    obj_after[1:, 0] += 1.0 * dt
    live = tracker.update(torch.zeros(n), torch.zeros(n), obj_after, palm_after,
                          giver_force=torch.tensor([1.0, 1.0, 0.0]), overflow_count=torch.tensor([0, 0, 2]),
                          reward=torch.tensor([0.5, 1.0, 2.0]), grasp_step=NO_GRASP.expand(n), at_target=AWAY.expand(n))
    assert live.all()
    # then worlds 0 and 2 stay still and world 1 succeeds: its (reset) state on that step is not measured
    ended = torch.tensor([0, 1, 0])
    obj_after[1] = obj[1] + 5.0
    tracker.update(ended, ended * SUCCESS, obj_after, palm_after, torch.ones(n), torch.tensor([0, 0, 2]),
                   reward=torch.tensor([0.25, 3.0, 0.0]), grasp_step=NO_GRASP.expand(n), at_target=AWAY.expand(n))
    records = tracker.records()
    assert records[0].max_speed_in_giver_frame == pytest.approx(0.0, abs=1e-5)
    assert records[0].max_speed_touching_giver == pytest.approx(0.1, rel=1e-3)
    assert records[1].max_speed_in_giver_frame == pytest.approx(1.0) and records[1].outcome_bits == SUCCESS
    assert records[1].length == 2 and classify_episode(records[1], THRESHOLDS) == "indetermination"
    assert records[2].max_speed_touching_giver == 0.0 and records[2].outcome_bits == 0
    assert records[2].overflow_steps == 2 and classify_episode(records[2], THRESHOLDS) == "fail"
    assert records[0].length == records[2].length == 2  # still pending: the measurements so far
    # the success step's reward is the ended episode's; the pending ones' returns are the sums so far
    assert [r.episode_return for r in records] == [0.75, 4.0, 2.0]
    # discounted from each episode's first step: r0 + 0.5 r1
    assert [r.discounted_return for r in records] == [0.625, 2.5, 2.0]


def test_speed_window_ignores_rattling_but_not_passing_through():
    # world 0 rattles by 2 cm per step in the giver hand (a 2 m/s one-step finite difference, going
    # nowhere); world 1 slides through the hand at a steady 1 m/s; both touch the giver throughout
    dt, n, steps = 0.01, 2, 30
    palm = torch.tensor([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]] * n)

    def run(window: float) -> tuple[EpisodeTracker, list[EpisodeRecord]]:
        tracker = EpisodeTracker(torch.ones(n, dtype=torch.int64), dt, Thresholds(speed_window=window), 0.99)
        tracker.start(torch.tensor([[0.01, 0.0, 0.0], [0.0, 0.0, 0.0]]), palm)
        zeros = torch.zeros(n)
        for step in range(1, steps + 1):
            obj = torch.tensor([[0.01 * (-1) ** step, 0.0, 0.0], [1.0 * dt * step, 0.0, 0.0]])
            tracker.update(zeros, zeros, obj, palm, torch.ones(n), zeros, zeros, NO_GRASP.expand(n), AWAY.expand(n))
        done = torch.ones(n)
        tracker.update(done, done * SUCCESS, torch.zeros(n, 3), palm, zeros, zeros, zeros, NO_GRASP.expand(n),
                       AWAY.expand(n))
        return tracker, tracker.records()

    tracker, (rattling, through) = run(0.1)
    assert tracker.window_steps == 10
    assert rattling.max_speed_in_giver_frame <= 0.02 / 0.1 + 1e-6  # at most 2 cm net over the window
    assert classify_episode(rattling, THRESHOLDS) == "success"
    assert through.max_speed_in_giver_frame == pytest.approx(1.0, rel=1e-3)
    assert classify_episode(through, THRESHOLDS) == "indetermination"
    _, (rattling_one_step, _) = run(dt)  # what a one-step finite difference made of the rattling
    assert rattling_one_step.max_speed_in_giver_frame == pytest.approx(2.0, rel=1e-3)


def test_tracker_takes_the_first_quota_episodes_of_every_world():
    # world 0 ends an episode at every step, world 1 every third step; quotas 3 and 1; rewards: world 0
    # gets step + 1, world 1 ten times that
    quota = torch.tensor([3, 1])
    tracker = EpisodeTracker(quota, 0.01, THRESHOLDS, gamma=0.5)
    palm = torch.tensor([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]] * 2)
    tracker.start(torch.zeros(2, 3), palm)
    bits = [ek.OUTCOME_DROP, SUCCESS, ek.OUTCOME_TIMEOUT, SUCCESS, SUCCESS, SUCCESS]
    for step in range(6):
        dones = torch.tensor([1, int(step % 3 == 2)])
        outcome = torch.tensor([bits[step], SUCCESS]) * dones
        reward = torch.tensor([1.0, 10.0]) * (step + 1)
        zeros = torch.zeros(2)
        tracker.update(dones, outcome, torch.zeros(2, 3), palm, zeros, zeros, reward, NO_GRASP.expand(2),
                       AWAY.expand(2))
    assert not tracker.pending.any() and tracker.count.tolist() == [3, 1]  # later episodes are not counted
    records = tracker.records()
    # only the first three of world 0 (not the later successes) and the first of world 1 count
    assert [(r.world, r.episode, r.outcome_bits, r.length) for r in records] == [
        (0, 0, ek.OUTCOME_DROP, 1), (0, 1, SUCCESS, 1), (0, 2, ek.OUTCOME_TIMEOUT, 1), (1, 0, SUCCESS, 3)]  # fmt: skip
    # each episode sums its own steps' rewards: world 1's later ones are not added to its counted episode
    assert [r.episode_return for r in records] == [1.0, 2.0, 3.0, 60.0]
    # the discount restarts with each episode: world 1's 10 + 0.5 * 20 + 0.25 * 30
    assert [r.discounted_return for r in records] == [1.0, 2.0, 3.0, 27.5]


def test_tracker_keeps_the_giver_palm_pose_each_episode_started_from():
    # a new random palm pose every step; world 0 ends an episode on steps 1 and 3 (quota 3: its third is still
    # pending at the end), world 1 on step 2 (quota 1, later episodes not counted). An ended world shows its
    # reset state on its ending step: that step's palm is the next episode's start.
    palms = torch.tensor(np.random.default_rng(1).normal(size=(5, 2, 7)), dtype=torch.float32)
    tracker = EpisodeTracker(torch.tensor([3, 1]), 0.01, THRESHOLDS, gamma=0.5)
    tracker.start(torch.zeros(2, 3), palms[0])
    dones = [[1, 0], [0, 1], [1, 0], [0, 1]]
    for step, done in enumerate(dones, start=1):
        done, zeros = torch.tensor(done), torch.zeros(2)
        tracker.update(done, done * SUCCESS, torch.zeros(2, 3), palms[step], zeros, zeros, zeros,
                       NO_GRASP.expand(2), AWAY.expand(2))  # fmt: skip
    records = tracker.records()
    assert [(r.world, r.episode) for r in records] == [(0, 0), (0, 1), (0, 2), (1, 0)]
    expected = [palms[0, 0], palms[1, 0], palms[3, 0], palms[0, 1]]
    for record, palm in zip(records, expected, strict=True):
        assert record.giver_palm_start == tuple(palm.tolist())
    assert records[2].outcome_bits == 0  # the pending one: its start is known before its ending


def test_tracker_discounts_the_rewards_after_the_first_grasp():
    # the env's grasp step: world 0 grasps at step 3 and ends at step 5 (the reset makes it -1), then a
    # second episode without a grasp; world 1 shows a grasp step only on its ending step, where the
    # value is the reset world's, not the ended episode's (not counted)
    quota = torch.tensor([2, 1])
    tracker = EpisodeTracker(quota, 0.01, THRESHOLDS, gamma=0.5)
    palm = torch.tensor([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]] * 2)
    tracker.start(torch.zeros(2, 3), palm)
    grasp_step = [[-1, -1], [-1, -1], [3, -1], [3, -1], [-1, 5], [-1, -1], [-1, -1]]
    dones = [[0, 0], [0, 0], [0, 0], [0, 0], [1, 1], [0, 0], [1, 0]]
    for step in range(7):
        done = torch.tensor(dones[step])
        tracker.update(done, done * ek.OUTCOME_TIMEOUT, torch.zeros(2, 3), palm, torch.zeros(2), torch.zeros(2),
                       torch.full((2,), step + 1.0), torch.tensor(grasp_step[step]), AWAY.expand(2))  # fmt: skip
    first, second, other = tracker.records()
    assert first.grasp_step == 3 and first.return_after_grasp == 4.0 + 0.5 * 5.0
    assert first.discounted_return == pytest.approx(1 + 0.5 * 2 + 0.25 * 3 + 0.125 * 4 + 0.0625 * 5)
    assert second.grasp_step == -1 and second.return_after_grasp == 0.0 and second.discounted_return == 6.0 + 3.5
    assert other.grasp_step == -1 and other.return_after_grasp == 0.0
    summary = summarize([first, second, other], THRESHOLDS)
    # only the grasped episode enters the mean after the grasp (all three end by time-out)
    assert summary["mean_return_after_grasp_by_ending"] == {"timeout": 6.5}


def test_a_time_out_held_at_the_target_with_the_giver_touching_is_told_apart():
    # three grasped worlds, the giver touching the object throughout, time out on the fourth step: world 0
    # holds it at the target from the start, world 1 only on the first step, world 2 never. The ending step
    # shows the reset state (away, not touching): the last measured step decides.
    n, palm = 3, torch.tensor([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]] * 3)
    tracker = EpisodeTracker(torch.ones(n, dtype=torch.int64), 0.01, THRESHOLDS, gamma=0.5)
    tracker.start(torch.zeros(n, 3), palm)
    at_target = [[1, 1, 0], [1, 0, 0], [1, 0, 0], [0, 0, 0]]
    touching = [[1, 1, 1], [1, 1, 1], [1, 1, 1], [0, 0, 0]]
    for step in range(4):
        done = torch.full((n,), float(step == 3))
        tracker.update(done, done * (ek.OUTCOME_TIMEOUT | ek.OUTCOME_GRASPED), torch.zeros(n, 3), palm,
                       torch.tensor(touching[step], dtype=torch.float32), torch.zeros(n), torch.zeros(n),
                       torch.ones(n, dtype=torch.int64), torch.tensor(at_target[step], dtype=torch.bool))  # fmt: skip
    records = tracker.records()
    assert [r.at_target_touching_giver for r in records] == [True, False, False]
    assert all(classify_episode(r, THRESHOLDS) == "fail" for r in records)
    assert summarize(records, THRESHOLDS)["endings"] == {"timeout_giver_touching": 1, "timeout_after_grasp": 2}
    # the flag names only grasped time-outs: a drop stays a drop, an ungrasped time-out a time-out
    assert summarize([episode(ek.OUTCOME_DROP | ek.OUTCOME_GRASPED, at_target_touching_giver=True),
                      episode(ek.OUTCOME_TIMEOUT, at_target_touching_giver=True)], THRESHOLDS)["endings"] == {
        "drop_after_grasp": 1, "timeout": 1}  # fmt: skip
