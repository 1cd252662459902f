#!/usr/bin/env python3
"""The layering of src/ (docs/development.md, "Where things are"): every room may include only the rooms
listed for it here, so dependencies point down, and no platform's library is linked by another
platform's or by a generic one (CMake's target_link_libraries). Fails naming each include that
points up or sideways, each such link, and each folder under src/ that is not a room."""
import pathlib
import re
import sys

# room -> the rooms it may include (besides itself). Generic libraries know no robot;
# platforms know no algorithm; the program's rooms sit on top.
ALLOWED = {
    "core": [],
    "stats": ["core"],
    "optimizer": ["core"],
    "regression": ["core"],
    "adaptation": ["core"],
    "resilience": ["core", "optimizer", "regression", "adaptation"],
    "baselines": ["core", "adaptation"],
    "ite": ["core", "optimizer", "regression", "adaptation"],
    "self_modeling": ["core", "optimizer", "adaptation"],
    "protocol": ["core", "adaptation"],
    "platform": ["core", "adaptation", "self_modeling"],
    # What every legged platform has (odometry, trial schedule, controller rule).
    "legged": ["core"],
    "hexapod": ["core", "legged"],
    # Drawing knows no robot; the hexapod's drawing is its own room.
    "render": ["core"],
    "hexapod/render": ["core", "legged", "hexapod", "render"],
    "hexapod/platform": ["core", "adaptation", "self_modeling", "platform", "legged", "hexapod",
                         "hexapod/render", "render"],
    "harness": ["core", "stats", "optimizer", "regression", "adaptation", "resilience",
                "baselines", "ite", "self_modeling", "protocol", "platform", "platforms"],
    # A robot described by a file (JSON next to its MJCF): a platform of its own.
    "mjcf_robot": ["core", "adaptation", "self_modeling", "platform", "legged", "render"],
    "platforms": ["core", "platform", "hexapod/platform", "mjcf_robot"],
    "experiments": ["core", "stats", "regression", "adaptation", "baselines", "ite", "resilience",
                    "platform", "platforms", "harness"],
    "report": ["core", "stats", "platform", "platforms", "harness"],
    # The hexapod's own commands, over the harness like the generic ones.
    "hexapod/tools": ["core", "stats", "adaptation", "self_modeling", "platform", "hexapod",
                      "hexapod/render", "render", "hexapod/platform", "harness"],
    "cli": ["core", "stats", "adaptation", "protocol", "platform", "platforms", "harness",
            "experiments", "report", "hexapod/tools"],
    # The Python module, over the harness like the command line.
    "python": ["core", "adaptation", "platform", "platforms", "harness"],
}

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)

# Libraries of one platform (or of a platform's own drawing): no other platform's library, and
# no generic library, may reach them through the CMake link graph.
PLATFORM_LIBRARIES = {
    "hexapod": {"tres_hexapod", "tres_hexapod_render", "tres_hexapod_platform"},
    "mjcf_robot": {"tres_mjcf_robot"},
}
GENERIC_LIBRARIES = ["tres_core", "tres_legged", "tres_render", "tres_platform",
                     "tres_adaptation"]
LINK = re.compile(r"target_link_libraries\(\s*(\w+)([^)]*)\)", re.MULTILINE)


def link_problems(src: pathlib.Path) -> list:
    """The links against PLATFORM_LIBRARIES, read from every CMakeLists.txt under src/."""
    links = {}
    for cmake in src.rglob("CMakeLists.txt"):
        for target, rest in LINK.findall(cmake.read_text()):
            links.setdefault(target, set()).update(
                w for w in rest.split() if w.startswith("tres_"))

    def reached(target):
        seen, todo = set(), [target]
        while todo:
            for t in links.get(todo.pop(), ()):
                if t not in seen:
                    seen.add(t)
                    todo.append(t)
        return seen

    problems = []
    for platform, own in PLATFORM_LIBRARIES.items():
        others = set().union(*(l for p, l in PLATFORM_LIBRARIES.items() if p != platform))
        for target in own:
            for bad in sorted(reached(target) & others):
                problems.append(f"{target} links {bad}: a platform may not link another")
    for target in GENERIC_LIBRARIES:
        for bad in sorted(reached(target) & set().union(*PLATFORM_LIBRARIES.values())):
            problems.append(f"{target} links {bad}: a generic library may not link a platform")
    return problems


def room_of(relative: str) -> str:
    """The longest room that is a prefix of a path under src/."""
    parts = relative.split("/")
    for n in range(len(parts) - 1, 0, -1):
        candidate = "/".join(parts[:n])
        if candidate in ALLOWED:
            return candidate
    return parts[0]


def main() -> int:
    src = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "src")
    problems = []
    for path in sorted(src.rglob("*")):
        if path.suffix not in (".hpp", ".cpp", ".in") or not path.is_file():
            continue
        relative = path.relative_to(src).as_posix()
        room = room_of(relative)
        if room not in ALLOWED:
            problems.append(f"{relative}: folder '{room}' is not a room of tests/layering_test.py")
            continue
        for included in INCLUDE.findall(path.read_text()):
            if "/" not in included:
                continue  # a generated header next to the file
            target = room_of(included)
            if target != room and target not in ALLOWED[room] and target in ALLOWED:
                problems.append(f"{relative}: includes {included}: '{room}' may not depend on "
                                f"'{target}'")
    problems += link_problems(src)
    for problem in problems:
        print(problem)
    print(f"layering: {len(problems)} includes or links against the layering" if problems
          else "layering: every include points down")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
