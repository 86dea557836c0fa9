#!/usr/bin/env python3
"""Writes the synthetic scatter diagram of cases/bbdb_prototype.toml (standard library only).

NOT a measured site. A joint model of the usual form (as in DNV-RP-C205 §3.6: a Weibull Hm0 and a
log-normal period given Hm0), with round parameters chosen here to look like an exposed
Atlantic-type site:
  Hm0 ~ Weibull, scale 2.0 m, shape 1.5;
  Te | Hm0 ~ log-normal, median 5.5 s + 1.5 s·(Hm0/m)^0.7, σ_ln = 0.12.
Each bin's occurrence is the model's probability over the bin (Hm0 ± 0.5 m, Te ± 0.5 s), by a
midpoint rule on a 40 × 40 sub-grid; the probability outside the matrix is dropped (the header says how much)
and the rest renormalized to sum to 1.

  python3 tools/synthetic_scatter.py > cases/bbdb_prototype_scatter.csv
"""

import math

HM0_BINS = [0.5, 1.5, 2.5, 3.5, 4.5, 5.5]
TE_BINS = [6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0]
SCALE_M, SHAPE = 2.0, 1.5
SIGMA_LN = 0.12


def hm0_density(h):
    x = h / SCALE_M
    return SHAPE / SCALE_M * x ** (SHAPE - 1.0) * math.exp(-(x**SHAPE)) if h > 0 else 0.0


def te_density(te, h):
    median = 5.5 + 1.5 * h**0.7
    z = (math.log(te) - math.log(median)) / SIGMA_LN
    return math.exp(-0.5 * z * z) / (te * SIGMA_LN * math.sqrt(2.0 * math.pi))


def bin_probability(h0, t0, n=40):
    total = 0.0
    dh, dt = 1.0 / n, 1.0 / n
    for i in range(n):
        h = h0 - 0.5 + (i + 0.5) * dh
        for j in range(n):
            t = t0 - 0.5 + (j + 0.5) * dt
            total += hm0_density(h) * te_density(t, h) * dh * dt
    return total


def main():
    p = {(h, t): bin_probability(h, t) for h in HM0_BINS for t in TE_BINS}
    kept = sum(p.values())
    print("# SYNTHETIC scatter diagram — not a measured site (tools/synthetic_scatter.py).")
    print("# Hm0 ~ Weibull(scale 2.0 m, shape 1.5); Te | Hm0 ~ log-normal, median 5.5 s + 1.5 s (Hm0/m)^0.7,")
    print(f"# σ_ln 0.12; bins Hm0 ± 0.5 m × Te ± 0.5 s; {100 * (1 - kept):.2f} % of the model outside the matrix dropped,")
    print("# the rest renormalized. Occurrence = share of the year.")
    print("hm0_m,te_s,occurrence")
    rows = [(h, t, p[(h, t)] / kept) for h in HM0_BINS for t in TE_BINS]
    rounded = [round(q, 6) for _, _, q in rows]
    # Put the rounding residue on the largest bin, so that the printed shares sum to 1 within 1e-6.
    largest = max(range(len(rows)), key=lambda k: rounded[k])
    rounded[largest] = round(rounded[largest] + 1.0 - sum(rounded), 6)
    for (h, t, _), q in zip(rows, rounded):
        if q > 0:
            print(f"{h},{t},{q:.6f}")


if __name__ == "__main__":
    main()
