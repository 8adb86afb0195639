#!/usr/bin/env python3
"""Writes the bad BROAD trials of fixtures/bad/broad/: one small MATLAB v5 `.mat` file per check of
`pislerp broad`'s trial reader (crates/pislerp-harness/src/broad_data/reader.rs), each a valid
8-row trial (`valid.mat`, written too) with exactly one thing wrong.

Generated files: do not edit, regenerate with
    python3 tools/gen_bad_broad.py
No dependencies: the MAT v5 layout (MathWorks, "MAT-File Format") is written here with `struct`,
uncompressed, little-endian. Dev tool only: neither tests nor the program run Python.
"""
import math
import os
import struct

ROWS = 8
MI_INT8, MI_UINT8, MI_INT16, MI_INT32, MI_UINT32, MI_DOUBLE, MI_MATRIX = 1, 2, 3, 5, 6, 9, 14
MX_DOUBLE, MX_INT16, MX_UINT8 = 6, 10, 9
# class -> (data type, struct code, bytes per value)
CLASSES = {MX_DOUBLE: (MI_DOUBLE, "d", 8), MX_INT16: (MI_INT16, "h", 2), MX_UINT8: (MI_UINT8, "B", 1)}


def element(kind, data):
    """One data element: its 8-byte tag and its data padded to 8 bytes."""
    pad = (-len(data)) % 8
    return struct.pack("<II", kind, len(data)) + data + b"\0" * pad


def matrix(name, rows, cols, values, cls=MX_DOUBLE):
    """A miMATRIX element: `values` column-major, as MATLAB stores them."""
    kind, code, _ = CLASSES[cls]
    assert len(values) == rows * cols
    body = element(MI_UINT32, struct.pack("<II", cls, 0))
    body += element(MI_INT32, struct.pack("<ii", rows, cols))
    body += element(MI_INT8, name.encode())
    body += element(kind, struct.pack("<%d%s" % (len(values), code), *values))
    return struct.pack("<II", MI_MATRIX, len(body)) + body


def header():
    text = b"MATLAB 5.0 MAT-file, written by pislerp tools/gen_bad_broad.py"
    return text.ljust(116, b" ") + b"\0" * 8 + struct.pack("<H", 0x0100) + b"IM"


def column_major(rows):
    return [r[c] for c in range(len(rows[0])) for r in rows]


def valid_vars(n=ROWS):
    """A trial at rest, z-up sensor frame: gravity up, a field with north and down parts."""
    gyr = [(0.01 * k, -0.02, 0.005) for k in range(n)]
    acc = [(0.0, 0.1, 9.81) for _ in range(n)]
    mag = [(20.0, 0.5, -40.0) for _ in range(n)]
    quat = [(1.0, 0.0, 0.0, 0.0) for _ in range(n)]
    movement = [0 if k < 2 else 1 for k in range(n)]
    return {
        "imu_gyr": (n, 3, column_major(gyr), MX_DOUBLE),
        "imu_acc": (n, 3, column_major(acc), MX_DOUBLE),
        "imu_mag": (n, 3, column_major(mag), MX_DOUBLE),
        "opt_quat": (n, 4, column_major(quat), MX_DOUBLE),
        "movement": (n, 1, movement, MX_UINT8),
        "sampling_rate": (1, 1, [285.714285714], MX_DOUBLE),
    }


def write(path, variables):
    with open(path, "wb") as f:
        f.write(header())
        for name, (rows, cols, values, cls) in variables.items():
            f.write(matrix(name, rows, cols, values, cls))


def with_var(name, value):
    v = valid_vars()
    v[name] = value
    return v


def without(name):
    v = valid_vars()
    del v[name]
    return v


CASES = {
    "valid": valid_vars(),
    "sampling_rate_1e300": with_var("sampling_rate", (1, 1, [1e300], MX_DOUBLE)),
    "sampling_rate_zero": with_var("sampling_rate", (1, 1, [0.0], MX_DOUBLE)),
    "sampling_rate_nan": with_var("sampling_rate", (1, 1, [math.nan], MX_DOUBLE)),
    "sampling_rate_two_values": with_var("sampling_rate", (1, 2, [100.0, 200.0], MX_DOUBLE)),
    "opt_quat_all_nan": with_var("opt_quat", (ROWS, 4, [math.nan] * (4 * ROWS), MX_DOUBLE)),
    "imu_mag_missing": without("imu_mag"),
    "imu_acc_two_columns": with_var("imu_acc", (ROWS, 2, [0.0] * (2 * ROWS), MX_DOUBLE)),
    "imu_gyr_int16": with_var("imu_gyr", (ROWS, 3, [0] * (3 * ROWS), MX_INT16)),
    "imu_mag_short": with_var("imu_mag", (ROWS - 1, 3, [1.0] * (3 * (ROWS - 1)), MX_DOUBLE)),
    "movement_int16": with_var("movement", (ROWS, 1, [1] * ROWS, MX_INT16)),
    "movement_two_columns": with_var("movement", (ROWS, 2, [1] * (2 * ROWS), MX_UINT8)),
    "one_row": valid_vars(1),
}


def main():
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures", "bad", "broad")
    os.makedirs(out, exist_ok=True)
    for name, variables in CASES.items():
        write(os.path.join(out, name + ".mat"), variables)
    # A file cut inside its third variable, and one that is not a MAT file at all.
    with open(os.path.join(out, "valid.mat"), "rb") as f:
        whole = f.read()
    with open(os.path.join(out, "cut_in_element.mat"), "wb") as f:
        f.write(whole[: len(whole) // 2 + 4])
    with open(os.path.join(out, "not_mat.mat"), "wb") as f:
        f.write(b"t_s,gyr_x_rad_s\n0,0\n")


if __name__ == "__main__":
    main()
