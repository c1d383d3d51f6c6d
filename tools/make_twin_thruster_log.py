#!/usr/bin/env python3
"""Writes configs/logs/twin_thruster_10hz.csv, the example thruster-level log of
configs/identify_twin_thruster*.json (issue 16 point 4).

A twin-thruster vessel made outside usvtune: the Fossen 3-DOF model written
out here and integrated by its own RK4 at 100 substeps per sample, the
thrusters at lever arm B = 0.5 m (tau_x = F_l + F_r, tau_y = 0,
tau_n = B/2 (F_l - F_r)), each following the static curve F = K1 n|n| of its
shaft speed n [rpm]. A PRBS in surge force and yaw moment, the issue's sensor
noise (2 cm, 0.002 rad, 0.01 m/s, 0.002 rad/s) from the script's own
xorshift generator. Columns: t, the six noisy channels, F_l, F_r [N] and
n_l, n_r [rpm]. Python floats print as the shortest round-trip text, so the
file is the same bytes on every run and machine.

  python3 tools/make_twin_thruster_log.py [out.csv]
"""
import math
import sys

# The hull of testing/foreign_log_maker.h (ForeignTruth): no quadratic damping.
M11, M22, M33, XU, YV, NR = 25.8, 33.8, 6.0, 2.0, 60.0, 6.0
B = 0.5  # lever arm [m]
K1 = 2e-5  # thrust curve [N / rpm^2]
RATE_HZ, DURATION_S, SUB = 10.0, 300.0, 100
NOISE = [0.02, 0.02, 0.002, 0.01, 0.01, 0.002]
MASK = (1 << 64) - 1


class Xorshift:
    def __init__(self, seed):
        self.s = 88172645463325252 ^ ((seed * 0x9E3779B97F4A7C15) & MASK)

    def uniform(self):
        s = self.s
        s ^= (s << 13) & MASK
        s ^= s >> 7
        s ^= (s << 17) & MASK
        self.s = s
        return (s >> 11) * 2.0**-53

    def normal(self):  # Box-Muller
        u1 = 1.0 - self.uniform()
        u2 = self.uniform()
        return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


def derivative(s, tau):
    psi, u, v, r = s[2], s[3], s[4], s[5]
    return [
        math.cos(psi) * u - math.sin(psi) * v,
        math.sin(psi) * u + math.cos(psi) * v,
        r,
        (tau[0] + M22 * v * r - XU * u) / M11,
        (tau[1] - M11 * u * r - YV * v) / M22,
        (tau[2] - (M22 - M11) * u * v - NR * r) / M33,
    ]


def rk4(s, tau, h):
    add = lambda a, b, k: [a[i] + k * b[i] for i in range(6)]
    k1 = derivative(s, tau)
    k2 = derivative(add(s, k1, h / 2), tau)
    k3 = derivative(add(s, k2, h / 2), tau)
    k4 = derivative(add(s, k3, h), tau)
    return [s[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(6)]


def rpm(force):  # the curve inverted: n = sign(F) sqrt(|F| / K1)
    return math.copysign(math.sqrt(abs(force) / K1), force)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "configs/logs/twin_thruster_10hz.csv"
    rng = Xorshift(16)
    ts = 1.0 / RATE_HZ
    n = round(DURATION_S * RATE_HZ) + 1
    hold = round(2.0 * RATE_HZ)
    s = [0.0, 0.0, 0.0, 0.5, 0.0, 0.0]
    surge, yaw = 2.0, 0.2
    rows = ["t,x,y,psi,u,v,r,F_l,F_r,n_l,n_r"]
    for k in range(n):
        if k % hold == 0:
            if rng.uniform() < 0.5:
                surge = 0.5 if surge > 1 else 2.0
            if rng.uniform() < 0.5:
                yaw = -yaw
        n_l, n_r = rpm(surge / 2 + yaw / B), rpm(surge / 2 - yaw / B)
        f_l, f_r = K1 * n_l * abs(n_l), K1 * n_r * abs(n_r)
        tau = [f_l + f_r, 0.0, B / 2 * (f_l - f_r)]
        z = [s[c] + NOISE[c] * rng.normal() for c in range(6)]
        rows.append(",".join(repr(x) for x in [k * ts] + z + [f_l, f_r, n_l, n_r]))
        for _ in range(SUB):
            s = rk4(s, tau, ts / SUB)
    with open(out, "w") as f:
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
