#!/usr/bin/env python3
"""What holding the slow bias terms changes: expected overlapping Allan deviations.

Prints, for the built-in profiles, the expected Allan deviation of the random walk (RRW) and the
Gauss-Markov (GM) bias terms updated every sample and updated every M samples with a zero-order hold
in between (pislerp-sensors, `drift_update_interval_s`), next to the white noise's at the same tau.

Method: the overlapping Allan variance of cluster size m is
AVAR(m) = -1/4 sum_i sum_j c_i c_j S(|i - j|), c = (-1/m x m, +1/m x m), with S(l) = E[(y_{k+l} -
y_k)^2] the structure function, averaged over the start index k (the overlapping estimator averages
over all starts, so over the phase of the updates). Held every M samples, a lag l = n M + r spans n
updates with probability 1 - r/M and n + 1 with probability r/M:
- random walk: S(l) = K^2 M dt (n + r/M) = K^2 l dt, the same as every sample: no change at any tau;
- Gauss-Markov: S(l) = 2 sigma^2 (1 - rho(l)), rho(l) = (1 - r/M) phi^n + (r/M) phi^(n+1),
  phi = exp(-M dt / tau_c), against rho(l) = exp(-l dt / tau_c) every sample (the held one is the
  linear interpolation of the other between multiples of M).
Used for the numbers in crates/pislerp-sensors/README.md ("Slow terms: update interval").
Run: python3 tools/held_drift_allan.py   (no dependencies)
"""
import math


def avar(m, s):
    """Overlapping Allan variance of cluster size m for structure function s(lag)."""
    # sum_i sum_j c_i c_j S(|i-j|) grouped by lag: weight of lag l in the double sum.
    total = 0.0
    n = 2 * m
    c = [-1.0 / m] * m + [1.0 / m] * m
    for lag in range(1, n):
        w = sum(c[i] * c[i + lag] for i in range(n - lag))
        total += 2.0 * w * s(lag)
    return -0.25 * total


def gm_s(sigma, tau_c, dt, every):
    phi = math.exp(-every * dt / tau_c)

    def s(lag):
        n, r = divmod(lag, every)
        rho = (1 - r / every) * phi ** n + (r / every) * phi ** (n + 1)
        return 2 * sigma * sigma * (1 - rho)

    return s


def rw_s(k, dt):
    return lambda lag: k * k * lag * dt


def main():
    interval_s = 0.1
    # (profile, sensor, unit, white density U/sqrt(Hz), RRW K U/sqrt(s), GM sigma U, GM tau_c s)
    cases = [
        ("consumer-mems", "gyroscope", "deg/s", 0.015, 1.0e-4, 0.005, 100.0),
        ("consumer-mems", "accelerometer", "m/s^2", 2.2555e-3, 0.0, 4.9e-3, 100.0),
    ]
    print("paper-table1: no random walk and no Gauss-Markov term: the interval changes nothing.")
    for rate in (60.0, 100.0):
        dt = 1.0 / rate
        every = max(1, round(interval_s * rate))
        print(f"\n{rate:.0f} Hz, interval {interval_s} s -> M = {every} samples")
        for profile, sensor, unit, dens, k, sigma, tau_c in cases:
            print(f"  {profile} {sensor} ({unit}):")
            print("    tau_s      white       RRW(any M)  GM every    GM held     GM rel. change  drift/white var")
            for m in sorted({1, max(1, every // 2), every, 2 * every, 10 * every}):
                tau = m * dt
                white = dens / math.sqrt(tau)
                rrw = math.sqrt(avar(m, rw_s(k, dt))) if k else 0.0
                gm1 = math.sqrt(avar(m, gm_s(sigma, tau_c, dt, 1)))
                gmh = math.sqrt(avar(m, gm_s(sigma, tau_c, dt, every)))
                share = (rrw ** 2 + gmh ** 2) / white ** 2
                print(
                    f"    {tau:<9.4f}  {white:.4e}  {rrw:.4e}  {gm1:.4e}  {gmh:.4e}  "
                    f"{gmh / gm1 - 1:+.2e}       {share:.1e}"
                )


if __name__ == "__main__":
    main()
