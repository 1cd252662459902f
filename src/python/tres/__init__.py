"""tres from Python: T-Resilience and the compared algorithms on a platform's damaged robot.

    import tres
    result = tres.adapt(damage="C", preset="quick", seed=1)      # as `tres adapt`
    print(result["controller"], result["true_displacement"], result["directory"])

    hexapod = tres.platform("hexapod")
    hexapod.self_model_trial(hexapod.reference_controller())     # {"displacement": ..., ...}

A robot of your own is any object with a method ``trial(controller)`` returning
``(displacement or None, duration)`` (or ``(None, duration, why it was lost)``, or
``(displacement or None, duration, why or "", (forward, left, up))`` with the body's mean
attitude); it may also take
``trial_id=``, the trial's number, 1, 2, ..., the same on a resume. ``tres.adapt(robot=...)``
runs on it instead of the built-in simulated robot, with the same journal: a stopped run
(an exception, Ctrl-C) continues with ``tres.adapt(resume=DIRECTORY, robot=...)``.

The computing is tres's C++ (the GIL is released meanwhile); errors arrive as
``tres.InputError`` (a ValueError: bad options or files) or RuntimeError, with the command's
messages.
"""
import json
import threading

from . import _tres
from ._tres import InputError, Platform, SimulatedRobot

__all__ = ["adapt", "platform", "algorithms", "platforms", "InputError", "Platform",
           "SimulatedRobot", "evidence_log_likelihood", "evidence_move"]


def platform(name="hexapod"):
    """A platform by name (as ``--platform``: hexapod, a description shipped under robots/,
    or a description file FILE.json)."""
    return Platform(name)


def evidence_log_likelihood(prediction, measured, attitude, settings):
    """The self-model update's log-likelihood of one trial under a model: ``prediction`` as
    ``Platform.self_model_trial`` returns it (None: diverged), ``measured`` the robot's
    displacement (None: lost), ``attitude`` its ``(forward, left, up)`` or None, ``settings``
    the update's settings as a run's config.json records them (``variant.self_model_update``)."""
    return _tres.evidence_log_likelihood(prediction, measured, attitude, json.dumps(settings))


def evidence_move(log_likelihoods, settings):
    """The candidate the update moves to (its index among the candidates) from the summed
    log-likelihoods of ``[model in use, candidate 0, ...]``, or None: the posterior with its
    prior and ``evidence_weight``, against ``move_posterior``."""
    return _tres.evidence_move(list(log_likelihoods), json.dumps(settings))


def algorithms():
    """The algorithms ``tres.adapt(algorithm=...)`` runs."""
    return [name.strip() for name in _tres.algorithm_names().split("|")]


def platforms():
    """The platforms ``tres.adapt(platform=...)`` knows."""
    names = [name.strip() for name in _tres.platform_names().split("|")]
    return [name for name in names if not name.startswith("FILE.json")]  # and any file


def adapt(platform=None, damage=None, algorithm=None, preset=None, seed=None, out=None,
          resume=None, robot=None, robot_name=None, progress=None, threads=0, budget=None,
          reset_time=None, remote_robot=None, robot_token=None, robot_timeout=None,
          render=False, quiet=False, **algorithm_options):
    """One run of ``tres adapt``: the same options (``None``: the command's default), the same
    run directory (``out``, or runs/... of the working directory) and result.json, returned as
    a dict with ``directory``, ``replayed`` and ``recorded`` (trials answered by the journal,
    run on the robot) besides.

    ``robot``: your own robot (see the module's help), named ``robot_name`` in config.json.
    ``progress``: called after each robot trial of this session with a dict (trial,
    controller, displacement or None, lost_reason, duration). ``quiet``: no progress lines on
    standard output. Other keywords are the algorithms' options without their dashes
    (``population=20``, ``transfer_every=4``, ``controllers="file.json"``).

    Ctrl-C stops the run before its next robot trial and raises KeyboardInterrupt with the
    way to resume it (``tres.adapt(resume=DIRECTORY)``)."""
    flags = _tres.algorithm_flags()
    given = {}
    if preset is not None:
        algorithm_options["preset"] = preset
    for key, value in algorithm_options.items():
        flag = "--" + key.replace("_", "-")
        if flag not in flags:
            raise InputError(f"tres.adapt has no option '{key}': the algorithms' options are "
                             + ", ".join(f[2:].replace("-", "_") for f in flags))
        given[flag] = value
    options = dict(platform=platform, damage=damage, algorithm=algorithm, seed=seed, out=out,
                   resume=resume, threads=threads, budget=budget, reset_time=reset_time,
                   remote_robot=remote_robot, robot_token=robot_token,
                   robot_timeout=robot_timeout, render=render)
    if robot is not None and robot_name is None:
        robot_name = type(robot).__name__
    stop = _tres.StopFlag()
    outcome = {}
    done = threading.Event()

    def run():
        try:
            outcome["result"] = _tres.adapt(options, given, robot, robot_name or "", progress,
                                            stop, quiet)
        except BaseException as error:  # handed to the caller's thread
            outcome["error"] = error
        finally:
            done.set()

    # The run computes in a thread of its own so that Ctrl-C reaches this one. (Not
    # Thread.join: interrupted, Python 3.11's join may return while the thread still runs.)
    worker = threading.Thread(target=run, name="tres.adapt")
    worker.start()
    try:
        while not done.wait(0.1):
            pass
    except KeyboardInterrupt:
        stop.set()
        done.wait()
        worker.join()
        if "error" in outcome:
            raise KeyboardInterrupt(str(outcome["error"])) from None
        raise
    worker.join()
    if "error" in outcome:
        raise outcome["error"]
    return outcome["result"]
