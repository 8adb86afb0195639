#!/usr/bin/env python3
"""Whether an estimator's error grows over a flight: total RMSE of the last and the first
`MINUTES` minutes (default 10) of an estimates CSV written by `pislerp run` (its `t_s` and
`err_total_deg` columns), and their ratio (issue 6's target: last <= 1.5 x first).

Dev tool (not used by tests). Usage:

    cargo run --release                                  # writes out/estimates_<label>.csv
    python3 tools/drift_ratio.py out/estimates_pi-slerp.csv [MINUTES]
"""

import csv
import math
import sys


def rms(values: list[float]) -> float:
    return math.sqrt(sum(v * v for v in values) / len(values))


def main() -> None:
    path = sys.argv[1]
    window_s = 60.0 * (float(sys.argv[2]) if len(sys.argv) > 2 else 10.0)
    rows = [(float(r["t_s"]), float(r["err_total_deg"])) for r in csv.DictReader(open(path, encoding="utf-8"))]
    if not rows:
        sys.exit(f"{path}: no samples")
    end = rows[-1][0]
    first = [e for t, e in rows if t < rows[0][0] + window_s]
    last = [e for t, e in rows if t >= end - window_s]
    print(f"first {window_s / 60:g} min {rms(first):.3f} deg, last {rms(last):.3f} deg, ratio {rms(last) / rms(first):.2f}")


if __name__ == "__main__":
    main()
