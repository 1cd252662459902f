"""The Python module: platforms, runs of tres adapt, robots written in Python, resume,
Ctrl-C, errors (tests/CMakeLists.txt runs it with the build's module on PYTHONPATH)."""
import json
import math
import os
import pathlib
import signal
import subprocess
import time

import pytest

import tres

# A T-Resilience run of 3 robot trials: seconds, not minutes.
TINY = dict(damage="C", seed=3, population=8, generations=8, transfer_every=4, quiet=True)


def trials_of(directory):
    lines = pathlib.Path(directory, "trials.jsonl").read_text().splitlines()
    return [json.loads(line) for line in lines]


class Wrapped:
    """A robot written in Python that runs the built-in simulated robot."""

    def __init__(self, damage, seed, fail_at=None, interrupt_at=None):
        self.robot = tres.platform("hexapod").simulated_robot(damage=damage, seed=seed)
        self.fail_at, self.interrupt_at = fail_at, interrupt_at
        self.calls = []

    def trial(self, controller, trial_id):
        self.calls.append(trial_id)
        if trial_id == self.fail_at:
            raise OSError("the robot's battery is flat")
        if trial_id == self.interrupt_at:
            os.kill(os.getpid(), signal.SIGINT)  # as Ctrl-C would
            time.sleep(0.5)  # the main thread sees it before the next trial
        return self.robot.trial(controller, trial_id)  # the form a robot of your own returns


def test_platform_gives_its_controller_damage_cases_and_self_model():
    hexapod = tres.platform("hexapod")
    assert hexapod.name == "hexapod" and hexapod.parameter_count == 24
    reference = hexapod.reference_controller()
    assert len(reference) == 24 and all(0 <= p <= 1 for p in reference)
    cases = {c["name"]: c for c in hexapod.damage_cases()}
    assert set("ABCDEFG") <= set(cases)
    assert cases["C"]["damage"] == hexapod.damage("C")
    trial = hexapod.self_model_trial(reference)
    assert trial["displacement"] > 0.1  # the tripod gait walks in the self-model
    assert trial["descriptor"].shape == (6, 100)  # feet x control steps, contacts 0 or 1
    assert set(trial["descriptor"].flatten()) == {0.0, 1.0}
    assert trial["tracked"] and trial["attitude"][2] > 0.9  # upright
    # With a leg lost put in, the self-model goes less far and leans.
    lost = hexapod.self_model_trial(reference, damage="lose:4")
    assert lost["displacement"] < trial["displacement"] - 0.05
    assert lost["attitude"] != trial["attitude"]
    assert hexapod.self_model_trial(reference, damage="none")["displacement"] == \
        trial["displacement"]
    assert "quadruped" in tres.platforms() and "ite" in tres.algorithms()


def test_the_self_model_answers_two_threads_at_once_from_a_fresh_import():
    # A fresh interpreter: the first self-model trials of the process, from two threads (they
    # deadlocked once, in the lazy import of numpy's C API).
    code = ("import concurrent.futures, tres\n"
            "h = tres.platform('hexapod'); c = h.reference_controller()\n"
            "with concurrent.futures.ThreadPoolExecutor(2) as pool:\n"
            "    r = list(pool.map(lambda d: h.self_model_trial(c, damage=d), ['none', 'lose:1']))\n"
            "print(r[0]['displacement'] > r[1]['displacement'])\n")
    out = subprocess.run([os.sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=30, check=True).stdout
    assert out.strip() == "True"


def test_the_candidate_damage_items_are_the_platforms_vocabulary():
    hexapod, quadruped = tres.platform("hexapod"), tres.platform("quadruped")
    items = hexapod.candidate_damage_items()
    assert len(items) == 54 and "lose:2" in items and "block:4.j1" in items
    assert all(hexapod.damage(item) for item in items)  # each one a damage the platform reads
    assert "lose:fr_hip" in quadruped.candidate_damage_items()


def test_the_candidates_beyond_a_lost_leg_leave_out_that_leg_s_joints():
    hexapod = tres.platform("hexapod")
    first = hexapod.candidate_damages([])
    assert len(first) == 54 and ["lose:2"] in first
    beyond = hexapod.candidate_damages(["lose:2"])
    assert ["lose:2", "lose:1"] in beyond and ["lose:2", "lose:2"] not in beyond
    assert not any(item.startswith("block:2.") or item.startswith("unpower:2.")
                   for damage in beyond for item in damage[1:])
    assert len(beyond) < len(first) - 1


def test_the_update_s_evidence_is_the_one_runs_use():
    settings = dict(gap_scale=0.05, gap_dof=1, tracked_attitude_scale=0.006,
                    tracked_attitude_dof=2, lost_attitude_scale=0.021, lost_attitude_dof=1,
                    lost_if_predicted_lost=0.9, lost_if_predicted_tracked=0.1,
                    current_prior=0.5, move_posterior=0.95, max_moves=2, evidence_weight=1)
    tracked = {"displacement": 0.3, "tracked": True, "attitude": None}
    # Measured 0.4 where 0.3 was predicted: P(tracked) times Cauchy's density of 0.1 m.
    cauchy = -math.log(math.pi * 0.05 * (1 + (0.1 / 0.05) ** 2))
    assert tres.evidence_log_likelihood(tracked, 0.4, None, settings) == \
        pytest.approx(math.log(0.9) + cauchy, abs=1e-12)
    assert tres.evidence_log_likelihood(None, None, None, settings) == \
        pytest.approx(math.log(0.9), abs=1e-12)  # diverged: predicted lost, and it was
    # 10 nats for candidate 1 move the update at full weight, not at a fifth of it.
    assert tres.evidence_move([-20.0, -30.0, -10.0], settings) == 1
    assert tres.evidence_move([-20.0, -30.0, -10.0], dict(settings, evidence_weight=0.2)) is None
    with pytest.raises(tres.InputError, match="evidence_weight"):
        tres.evidence_move([0.0, 0.0], dict(settings, evidence_weight=2))


def test_errors_are_exceptions_with_the_commands_messages(program, run_dir):
    with pytest.raises(tres.InputError) as error:
        tres.adapt(damage="Z", out=run_dir("z"), quiet=True)
    command = subprocess.run([program, "adapt", "--damage", "Z", "--out", run_dir("z2")],
                             capture_output=True, text=True)
    assert command.returncode == 2
    assert str(error.value) in command.stderr
    with pytest.raises(tres.InputError, match="controller"):
        tres.platform("hexapod").self_model_trial([0.5] * 3)
    with pytest.raises(tres.InputError, match="no option 'populaton'"):
        tres.adapt(damage="C", populaton=8)


def test_python_robot_gives_the_built_in_robots_result(run_dir):
    built_in = tres.adapt(out=run_dir("built-in"), **TINY)
    wrapped = Wrapped("C", seed=3)
    events = []
    mine = tres.adapt(out=run_dir("python"), robot=wrapped, progress=events.append, **TINY)
    assert wrapped.calls == [1, 2, 3]
    assert [e["trial"] for e in events] == [1, 2, 3]
    assert mine["controller"] == built_in["controller"]
    assert mine["best_trial"] == built_in["best_trial"]
    assert mine["measured_displacement"] == built_in["measured_displacement"]
    assert [t["performance"] for t in trials_of(mine["directory"])] == \
        [t["performance"] for t in trials_of(built_in["directory"])]
    assert [t.get("attitude") for t in trials_of(mine["directory"])] == \
        [t.get("attitude") for t in trials_of(built_in["directory"])]
    assert built_in["true_displacement"] is not None
    assert mine["true_displacement"] is None  # the harness cannot simulate your robot
    config = json.loads(pathlib.Path(mine["directory"], "config.json").read_text())
    assert config["own_robot"] == {"name": "Wrapped"}


def test_a_stopped_python_robot_run_resumes_from_its_journal(run_dir):
    whole = tres.adapt(out=run_dir("whole"), robot=Wrapped("C", seed=3), **TINY)
    directory = run_dir("stopped")
    with pytest.raises(RuntimeError, match="battery is flat") as error:
        tres.adapt(out=directory, robot=Wrapped("C", seed=3, fail_at=3), **TINY)
    assert "the run stopped after 2 of 3 trials" in str(error.value)
    with pytest.raises(tres.InputError, match="own robot 'Wrapped'"):
        tres.adapt(resume=directory, quiet=True)  # not without its robot
    again = Wrapped("C", seed=3)
    resumed = tres.adapt(resume=directory, robot=again, quiet=True)
    assert again.calls == [3] and resumed["replayed"] == 2 and resumed["recorded"] == 1
    assert resumed["controller"] == whole["controller"]
    assert resumed["measured_displacement"] == whole["measured_displacement"]


def test_ctrl_c_stops_a_run_that_resumes(run_dir):
    directory = run_dir("interrupted")
    with pytest.raises(KeyboardInterrupt, match="--resume"):
        tres.adapt(out=directory, robot=Wrapped("C", seed=3, interrupt_at=2), **TINY)
    assert [t["trial_id"] for t in trials_of(directory)] == [1, 2]
    assert not pathlib.Path(directory, "result.json").exists()
    resumed = tres.adapt(resume=directory, robot=Wrapped("C", seed=3), quiet=True)
    assert resumed["replayed"] == 2 and resumed["trials"] == 3


def test_a_python_run_resumes_from_the_command(program, run_dir):
    directory = run_dir("mixed")
    with pytest.raises(KeyboardInterrupt):
        def interrupt(event):
            if event["trial"] == 1:
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.5)
        tres.adapt(out=directory, progress=interrupt, **TINY)
    command = subprocess.run([program, "adapt", "--resume", directory], capture_output=True,
                             text=True)
    assert command.returncode == 0, command.stderr
    result = json.loads(pathlib.Path(directory, "result.json").read_text())
    assert result["trials"] == 3
