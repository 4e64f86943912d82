#!/usr/bin/env python3
"""Compares two displacements.csv files of `rgbdmon process` (e.g. x86-64 vs aarch64 runs on
the same bundles) and fails when they differ beyond a tolerance.

Rows are paired by their reference keypoint (ref_u, ref_v): a feature is the same feature on
both machines when its reference position agrees to --px. Paired rows must agree on the
displacement columns (dx_mm, dy_mm, dh_mm, d3d_mm) to --mm and on the current position
(cur_u, cur_v) to --px. At least --min-paired of the features of either file must be paired
(sub-pixel refinement near a threshold may keep or drop a feature on one machine only).

usage: compare_displacements.py A.csv B.csv [--mm 0.01] [--px 0.01] [--min-paired 0.98]
Prints one summary line per run and the worst differences; exit 0 = within tolerance.
"""
import argparse
import csv
import sys

DISPLACEMENT = ("dx_mm", "dy_mm", "dh_mm", "d3d_mm")
POSITION = ("cur_u", "cur_v")


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for i, r in enumerate(rows):
        try:
            for k in ("ref_u", "ref_v") + DISPLACEMENT + POSITION:
                r[k] = float(r[k])
        except (KeyError, ValueError) as e:
            sys.exit(f"{path}: line {i + 2}: column {e} missing or not a number")
    return rows


def pair(a, b, px):
    """Pairs each row of a with the nearest unpaired row of b at the same reference keypoint."""
    grid = {}
    for j, r in enumerate(b):
        grid.setdefault((round(r["ref_u"]), round(r["ref_v"])), []).append(j)
    used, pairs = set(), []
    for r in a:
        best, best_d = None, px
        cu, cv = round(r["ref_u"]), round(r["ref_v"])
        for du in (-1, 0, 1):
            for dv in (-1, 0, 1):
                for j in grid.get((cu + du, cv + dv), ()):
                    d = max(abs(r["ref_u"] - b[j]["ref_u"]), abs(r["ref_v"] - b[j]["ref_v"]))
                    # strict '<' after the first: of equally near rows (features sharing a
                    # reference keypoint) the first in file order, so identical files pair 1:1
                    if j not in used and (d < best_d or (best is None and d <= px)):
                        best, best_d = j, d
        if best is not None:
            used.add(best)
            pairs.append((r, b[best]))
    return pairs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--mm", type=float, default=0.01, help="tolerance on displacements (mm)")
    ap.add_argument("--px", type=float, default=0.01, help="tolerance on image positions (px)")
    ap.add_argument("--min-paired", type=float, default=0.98, help="fraction of features paired")
    o = ap.parse_args()

    a, b = read(o.a), read(o.b)
    pairs = pair(a, b, o.px)
    frac = len(pairs) / max(len(a), len(b), 1)
    worst = {k: 0.0 for k in DISPLACEMENT + POSITION}
    exact = 0
    for ra, rb in pairs:
        diffs = {k: abs(ra[k] - rb[k]) for k in worst}
        exact += all(d == 0 for d in diffs.values())
        for k, d in diffs.items():
            worst[k] = max(worst[k], d)
    mm = max(worst[k] for k in DISPLACEMENT)
    px = max(worst[k] for k in POSITION)
    print(f"compare: {len(a)} vs {len(b)} features, {len(pairs)} paired ({100 * frac:.1f} %), "
          f"{exact} identical to the printed digits")
    print("compare: max |difference| " + ", ".join(f"{k} {v:.4f}" for k, v in worst.items()))
    ok = bool(pairs) and frac >= o.min_paired and mm <= o.mm and px <= o.px
    print(f"compare: {'within' if ok else 'OUTSIDE'} tolerance "
          f"(paired >= {o.min_paired:.2f}, displacement <= {o.mm} mm, position <= {o.px} px)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
