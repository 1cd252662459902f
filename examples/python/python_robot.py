#!/usr/bin/env python3
"""A robot written in Python behind T-Resilience, in-process: no server, no protocol.

    PYTHONPATH=build/python python3 examples/python/python_robot.py --out runs/mine

Your robot is any object with a method trial(controller) -> (displacement or None, duration),
or (displacement or None, duration, why it was lost or "", the body's mean attitude); the places a hardware user fills in are marked HARDWARE. This one stands in for hardware with
tres's simulated hexapod, damaged as in case C. Stop it with Ctrl-C and continue it with
--resume DIR: the journal keeps the trials already run."""
import argparse

import tres

RESET_TIME = 10.0  # [s] putting the robot back at its start


class MyRobot:
    def __init__(self):
        # HARDWARE: connect to your robot. Here: the simulated hexapod with case C's damage.
        self.simulated = tres.platform("hexapod").simulated_robot(damage="C", seed=1)

    def trial(self, controller, trial_id):
        """HARDWARE: run the 24-parameter controller for 3 s, measure how far the robot went
        forward with its own sensors, put it back. None when the measurement was lost. The
        attitude, world up in the body's axes (forward, left, up) averaged over the trial, is
        what an IMU's gravity reading gives; return None in its place without one."""
        displacement, duration, lost_reason, attitude = self.simulated.trial(controller, trial_id)
        return displacement, duration, lost_reason, attitude


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="the run directory (new)")
    parser.add_argument("--resume", help="continue the stopped run in this directory")
    a = parser.parse_args()
    robot = MyRobot()
    if a.resume:
        result = tres.adapt(resume=a.resume, robot=robot)
    else:
        result = tres.adapt(damage="C", preset="quick", out=a.out, robot=robot,
                            robot_name="my hexapod")
    print(f"best measured: {result['measured_displacement']:.3f} m with {result['controller']}")


if __name__ == "__main__":
    main()
