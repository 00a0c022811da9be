"""Small readers for test decks' outputs (per-step text dumps, fix print files)."""

import numpy as np


def read_custom_dump(path):
    """{step: (columns, array)} of a LAMMPS custom dump, read at full precision."""
    frames = {}
    lines = open(path).read().splitlines()
    k = 0
    while k < len(lines):
        step = int(lines[k + 1])
        n = int(lines[k + 3])
        cols = lines[k + 8].split()[2:]
        frames[step] = (cols, np.loadtxt(lines[k + 9:k + 9 + n], ndmin=2))
        k += 9 + n
    return frames


def column(frames, name):
    """(steps, values[step, atom]) of one column."""
    steps = sorted(frames)
    cols = frames[steps[0]][0]
    j = cols.index(name)
    return np.array(steps), np.array([frames[s][1][:, j] for s in steps])
