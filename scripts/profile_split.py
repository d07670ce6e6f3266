#!/usr/bin/env python3
"""Where a run's time goes, from a `perf record -g` of it: each sample's own function (its
self time) put in one of the parts of a physics step by its name, and for each part the
share of all samples.

    perf record -g -o perf.data -- target/release/watchmaker effort GENOME --robot 0.1 \\
        --seconds 20 --solver rule
    python3 scripts/profile_split.py perf.data

The parts: the joints' rows (building and solving them), the contacts' (the narrow phase,
its manifolds, their constraints), the broad phase, the redone step's copy of the world
(what a sample's call chain spends under the stepper's snapshot), the rest of Rapier (the
island solver's own loops, integration, body and collider updates), Bevy (its schedule,
ECS, tasks), the app's own code and the rest (memory, the kernel, libc).
"""

import re
import subprocess
import sys
from collections import Counter

# Checked in order: the first whose pattern the function's name matches takes the sample.
PARTS = [
    ("the redone step's copy", re.compile(r"stepper.*snapshot|Snapshot")),
    ("joints", re.compile(r"[Jj]oint|GenericJoint|JointConstraint|joint_constraint")),
    ("contacts", re.compile(r"[Cc]ontact|[Mm]anifold|narrow_phase|NarrowPhase|cuboid_cuboid|"
                            r"polygon|clip|sat::|DefaultContactDispatcher|PersistentQueryDispatcher")),
    ("broad phase", re.compile(r"[Bb]road[_ ]?[Pp]hase|[Bb]vh|BvhNode|aabb|Aabb")),
    ("the rest of Rapier", re.compile(r"rapier|parry|[Ii]sland|SolverBody|solver_body|"
                                      r"velocity_solver|VelocitySolver|integrat")),
    ("Bevy", re.compile(r"bevy|async_executor|async_task|futures_lite")),
    ("the app", re.compile(r"watchmaker")),
]


def part_of(symbol, chain):
    """The part a sample belongs to: its call chain names the redo's copy, or its own symbol."""
    if any(PARTS[0][1].search(frame) for frame in chain):
        return PARTS[0][0]
    for name, pattern in PARTS[1:]:
        if pattern.search(symbol):
            return name
    return "memory, libc, kernel and the rest"


def samples(perf_data):
    """Each sample's call chain, innermost frame first, as `perf script` prints it."""
    out = subprocess.run(["perf", "script", "-i", perf_data, "-F", "ip,sym", "--no-demangle"],
                         check=True, capture_output=True, text=True, errors="replace").stdout
    chain = []
    for line in out.splitlines():
        line = line.strip()
        if not line:
            if chain:
                yield chain
            chain = []
            continue
        parts = line.split(None, 1)
        chain.append(demangle(parts[1]) if len(parts) > 1 else "[unknown]")
    if chain:
        yield chain


def demangle(symbol):
    """Rust's mangled names read well enough for the patterns without rustfilt."""
    return symbol.replace("$LT$", "<").replace("$GT$", ">").replace("..", "::")


def main():
    counts = Counter()
    total = 0
    for chain in samples(sys.argv[1] if len(sys.argv) > 1 else "perf.data"):
        counts[part_of(chain[0], chain)] += 1
        total += 1
    print(f"{total} samples")
    for name, n in counts.most_common():
        print(f"{name}: {100 * n / total:.1f}%")


if __name__ == "__main__":
    main()
