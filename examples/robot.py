#!/usr/bin/env python3
"""A minimal robot for tres's robot protocol (docs/robot-protocol.md); Python 3 standard
library only.

    python3 examples/robot.py --port 5555          # then, in another shell:
    build/tres adapt --damage C --robot tcp://127.0.0.1:5555

It speaks protocol version 1: hello, ping, trial (answered from its record when repeated)
and errors. Its "walk" is fake (a deterministic number) so that tests can drive it; the
places a hardware user fills in are marked HARDWARE.
"""
import argparse
import hmac
import json
import math
import socketserver
import sys
import threading

PROTOCOL_VERSION = 1
MAX_LINE_BYTES = 1 << 20

# --- HARDWARE: describe your robot -----------------------------------------------------
ROBOT_NAME = "example robot (fake walk)"
PARAMETER_COUNT = 24  # tres's hexapod controller: 24 values in [0, 1]
TRIAL_DURATION = 3.0  # [s]
RESET_TIME = 10.0  # [s] putting the robot back at its start


def walk(parameters, duration):
    """HARDWARE: run the controller `parameters` for `duration` seconds and measure how far
    the robot went forward with its own sensors (e.g. SLAM, odometry).

    Returns (displacement in metres or None when the measurement was lost, the reason it was
    lost or "", a dict of extra readings). This fake one is deterministic."""
    displacement = sum((i + 1) * p for i, p in enumerate(parameters)) / 100.0
    return displacement, "", {"fake_walk": True}


def reset_robot():
    """HARDWARE: put the robot back at its start position (or ask a human to)."""


# --- The protocol ------------------------------------------------------------------------


class ProtocolError(Exception):
    def __init__(self, code, message):
        super().__init__(message)
        self.code = code


class Robot:
    """The robot and its record of answered trials: one trial at a time, and a repeated
    request (same session, same trial id) answered from the record, never run twice."""

    def __init__(self, record_path=None):
        self.lock = threading.Lock()
        self.record = {}  # (session, trial_id) -> (request text, answer)
        self.record_file = None
        if record_path:  # HARDWARE: keep the record on disk so it survives a restart
            try:
                with open(record_path) as f:
                    for line in f:
                        entry = json.loads(line)
                        key = (entry["session"], entry["trial_id"])
                        self.record[key] = (entry["request"], entry["answer"])
            except FileNotFoundError:
                pass
            self.record_file = open(record_path, "a")

    def trial(self, session, message):
        trial_id = message.get("trial_id")
        parameters = message.get("parameters")
        if not isinstance(trial_id, int) or isinstance(trial_id, bool) or trial_id < 1:
            raise ProtocolError("bad_request", "'trial_id' is not a whole number >= 1")
        if not isinstance(parameters, list) or not all(
            isinstance(p, (int, float)) and not isinstance(p, bool) and math.isfinite(p)
            for p in parameters
        ):
            raise ProtocolError("bad_request", "'parameters' is not a list of numbers")
        if len(parameters) != PARAMETER_COUNT or not all(0 <= p <= 1 for p in parameters):
            raise ProtocolError(
                "invalid_parameters", f"this robot takes {PARAMETER_COUNT} values in [0, 1]"
            )
        duration = message.get("duration", TRIAL_DURATION)
        request = json.dumps({"parameters": parameters, "duration": duration}, sort_keys=True)
        key = (session, trial_id)
        with self.lock:  # a resend waits here while its trial runs, then finds it recorded
            if key in self.record:
                recorded_request, answer = self.record[key]
                if recorded_request != request:
                    raise ProtocolError("conflict", f"trial {trial_id} was another request")
                return dict(answer, replayed=True)
            if message.get("resend"):
                raise ProtocolError("no_record", f"no record of trial {trial_id}")
            try:
                displacement, lost_reason, readings = walk(parameters, duration)
                reset_robot()
            except Exception as e:  # the robot failed: nothing is recorded
                raise ProtocolError("robot_failure", str(e))
            answer = {
                "type": "result",
                "trial_id": trial_id,
                "performance": displacement,
                "lost_reason": lost_reason if displacement is None else "",
                "duration": duration + RESET_TIME,
                "readings": readings,
            }
            self.record[key] = (request, answer)
            if self.record_file:
                entry = {"session": session, "trial_id": trial_id, "request": request,
                         "answer": answer}
                self.record_file.write(json.dumps(entry) + "\n")
                self.record_file.flush()
            return answer


def hello_reply():
    return {
        "type": "hello",
        "protocol": PROTOCOL_VERSION,
        "robot": ROBOT_NAME,
        "capabilities": ["gait_trial"],
        "parameter_count": PARAMETER_COUNT,
        "trial_duration": TRIAL_DURATION,
    }


def error(code, message, id=None):
    reply = {"type": "error", "code": code, "message": message}
    if id is not None:
        reply["id"] = id
    return reply


class Handler(socketserver.StreamRequestHandler):
    def send(self, message):
        self.wfile.write((json.dumps(message) + "\n").encode())

    def handle(self):
        session = None
        while True:
            line = self.rfile.readline(MAX_LINE_BYTES + 1)
            if not line:
                return
            if len(line) > MAX_LINE_BYTES:
                self.send(error("line_too_long", f"a line is at most {MAX_LINE_BYTES} bytes"))
                return
            try:
                message = json.loads(line)
                if not isinstance(message, dict) or not isinstance(message.get("type"), str):
                    raise ValueError("not an object with a 'type'")
            except ValueError as e:
                self.send(error("bad_request", f"not a protocol message: {e}"))
                continue
            kind = message["type"]
            if kind == "hello":
                if message.get("protocol") != PROTOCOL_VERSION:
                    self.send(error("unsupported_version",
                                    f"this robot speaks protocol version {PROTOCOL_VERSION}"))
                    return
                token = self.server.token
                if token and not hmac.compare_digest(str(message.get("token", "")), token):
                    self.send(error("unauthorized", "wrong or missing token"))
                    return
                session = str(message.get("session") or f"connection-{id(self)}")
                self.send(hello_reply())
            elif session is None:
                self.send(error("hello_first", "send a hello first"))
            elif kind == "ping":
                self.send({"type": "pong"})
            elif kind == "trial":
                try:
                    self.send(self.server.robot.trial(session, message))
                except ProtocolError as e:
                    trial_id = message.get("trial_id")
                    self.send(error(e.code, str(e), trial_id if isinstance(trial_id, int) else None))
            elif kind == "one_leg_action":
                self.send(error("unsupported", "this robot does not do one-leg actions"))
            else:
                self.send(error("bad_request", f"unknown message type '{kind}'"))


class Server(socketserver.ThreadingTCPServer):
    daemon_threads = True
    allow_reuse_address = True


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on [127.0.0.1]")
    parser.add_argument("--port", type=int, default=5555, help="port; 0: a free one [5555]")
    parser.add_argument("--token", help="shared token every client must send")
    parser.add_argument("--record", help="file keeping the record of answered trials")
    args = parser.parse_args()
    with Server((args.host, args.port), Handler) as server:
        server.robot = Robot(args.record)
        server.token = args.token
        print(f"listening on tcp://{args.host}:{server.server_address[1]}", flush=True)
        try:
            server.serve_forever()
        except KeyboardInterrupt:
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
