#!/usr/bin/python3
"""Times adit's signed EDT against scipy.ndimage.distance_transform_edt on the same frames.

Usage: /usr/bin/python3 tools/scripts/esdt_vs_scipy.py --adit build/release/bin/adit [--sizes 50 100]

Each frame is a 5 m cube around a vehicle in a horizontal tunnel with a side branch, rock
everywhere else (the same frame as bench/esdt_bench.cpp's BM_Esdt/N), saved as a uint8 .npy
(0 free, 100 occupied) with N^3 voxels at 5/N m. scipy's signed transform is computed the way
adit defines it: edt(free) on free voxels, minus edt(occupied) on occupied voxels, with
sampling = resolution. Both timings are medians over --repeat runs of the transform alone
(adit's `--repeat` line times threshold + signed EDT, no file I/O). The outputs are compared
once (max abs difference, metres). Exit code 0 when every size ran and agreed, 1 otherwise.

With --rounds R (default 3) each frame is timed R times, adit and scipy in turn (A B, B A, ...),
and the ratio is the median of the R paired ratios; the worst round's ratio is printed beside
it. Why: on a shared machine a burst of load over one program's back-to-back repeats moved a
single ratio by 1.5x either way; pairs taken close in time see the same machine.
With --json PATH the rows are also written to PATH as a JSON list (for tools/scripts/ratios.sh).

With --kinds K... (or --kinds all) the frames are instead adit's synthetic frame kinds
(tools/sim/frame_kinds.h, `adit esdt --kind K --size N`): adit builds each frame and dumps
its thresholded grid, which scipy then transforms, so both time the very same voxels.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy import ndimage

FRAME_SIZE_M = 5.0


def tunnel_frame(n):
    """uint8 (n, n, n) in (z, y, x) C order: 0 free, 100 occupied. Keep in step with the bench."""
    res = FRAME_SIZE_M / n
    c = (np.arange(n) + 0.5) * res - FRAME_SIZE_M / 2
    z, y, x = np.meshgrid(c, c, c, indexing="ij")
    in_height = (z > -0.8) & (z < 1.2)
    tunnel = (y > -1.0) & (y < 1.4)
    branch = (x > 0.4) & (x < 2.4) & (y > 0.2)
    free = in_height & (tunnel | branch)
    return np.where(free, 0, 100).astype(np.uint8)


def scipy_signed(frame, res):
    occupied = frame > 70
    free = ~occupied
    to_occupied = ndimage.distance_transform_edt(free, sampling=res)
    to_free = ndimage.distance_transform_edt(occupied, sampling=res)
    # scipy has no convention for a grid without the other class; adit's is +-inf.
    if not occupied.any():
        to_occupied = np.full(frame.shape, np.inf)
    if not free.any():
        to_free = np.full(frame.shape, np.inf)
    return np.where(occupied, -to_free, to_occupied)


def time_scipy(frame, res, repeat):
    times = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = scipy_signed(frame, res)
        times.append((time.perf_counter() - t0) * 1e3)
    return float(np.median(times)), out


def run_adit_cmd(cmd):
    """Runs an `adit esdt ... --repeat N` command line; returns (median_ms, error or None)."""
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    except (OSError, subprocess.TimeoutExpired) as e:
        return None, f"adit esdt failed to run: {e}"
    if proc.returncode != 0:
        msg = (proc.stderr.strip() or proc.stdout.strip()).splitlines()
        return None, f"adit esdt failed (exit {proc.returncode}): {msg[-1] if msg else ''}"
    for line in proc.stdout.splitlines():
        line = line.strip()
        if line.startswith("{"):
            try:
                return float(json.loads(line)["median_ms"]), None
            except (ValueError, KeyError) as e:
                return None, f"adit esdt printed a bad JSON line {line!r}: {e}"
    return None, f"adit esdt printed no JSON line with median_ms: {proc.stdout.strip()!r}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--adit", required=True, help="path of the adit program")
    ap.add_argument("--sizes", type=int, nargs="+", default=[50, 100], help="frame edge in voxels")
    ap.add_argument("--repeat", type=int, default=11, help="runs per timing (median)")
    ap.add_argument("--rounds", type=int, default=3,
                    help="paired timings of each frame, adit and scipy in turn (median ratio)")
    ap.add_argument("--json", metavar="PATH", help="also write the rows to PATH as JSON")
    ap.add_argument("--kinds", nargs="+", metavar="KIND",
                    help="adit's synthetic frame kinds instead of the tunnel ('all': every kind)")
    args = ap.parse_args()
    if args.repeat < 1:
        ap.error(f"--repeat must be >= 1, got {args.repeat}")
    if args.rounds < 1:
        ap.error(f"--rounds must be >= 1, got {args.rounds}")
    if any(n < 1 for n in args.sizes):
        ap.error(f"--sizes must be >= 1, got {args.sizes}")
    if not os.access(args.adit, os.X_OK):
        print(f"esdt_vs_scipy: --adit {args.adit}: not an executable file", file=sys.stderr)
        return 2

    kinds = [None]
    if args.kinds:
        kinds = args.kinds
        if kinds == ["all"]:
            proc = subprocess.run([args.adit, "esdt", "--list-kinds"], capture_output=True, text=True)
            if proc.returncode != 0:
                print(f"esdt_vs_scipy: adit esdt --list-kinds failed: {proc.stderr.strip()}",
                      file=sys.stderr)
                return 2
            kinds = proc.stdout.split()
    ok = True
    rows = []
    with tempfile.TemporaryDirectory(prefix="esdt_vs_scipy_") as tmp:
        for n, kind in [(n, k) for n in args.sizes for k in kinds]:
            res = FRAME_SIZE_M / n
            path_out = os.path.join(tmp, f"esdf_{n}.npy")
            if kind is None:
                frame = tunnel_frame(n)
                path_in = os.path.join(tmp, f"tunnel_{n}.npy")
                np.save(path_in, frame)
                adit_cmd = [args.adit, "esdt", path_in, path_out, "--resolution", repr(res),
                            "--repeat", str(args.repeat)]
                adit_ms, err = run_adit_cmd(adit_cmd)
            else:
                path_occ = os.path.join(tmp, f"{kind}_{n}.npy")
                adit_cmd = [args.adit, "esdt", "--kind", kind, "--size", str(n), path_out,
                            "--repeat", str(args.repeat)]
                # The first run also dumps the thresholded grid, which scipy then transforms.
                adit_ms, err = run_adit_cmd(adit_cmd + ["--dump-occupied", path_occ])
                frame = np.load(path_occ).astype(np.uint8) * 100 if err is None else None
                if frame is None:
                    print(f"{kind} {n}: {err}", file=sys.stderr)
                    ok = False
                    rows.append((n, kind, n ** 3, float("nan"), float("nan"), None, None,
                                 None, None))
                    continue
            scipy_ms, reference = time_scipy(frame, res, args.repeat)
            # Further rounds, the order swapped each time: (scipy, adit) pairs close in time.
            scipy_times, adit_times = [scipy_ms], [adit_ms]
            for r in range(1, args.rounds if err is None else 1):
                if r % 2 == 1:
                    scipy_r, _ = time_scipy(frame, res, args.repeat)
                    adit_r, err_r = run_adit_cmd(adit_cmd)
                else:
                    adit_r, err_r = run_adit_cmd(adit_cmd)
                    scipy_r, _ = time_scipy(frame, res, args.repeat)
                if err_r is not None:
                    err = err_r
                    break
                scipy_times.append(scipy_r)
                adit_times.append(adit_r)
            diff = None
            if err is None:
                try:
                    got = np.load(path_out)
                except (OSError, ValueError) as e:
                    err = f"cannot read adit's output {path_out}: {e}"
                else:
                    if got.shape != reference.shape:
                        err = f"adit's output shape {got.shape} != input shape {reference.shape}"
                    else:
                        g64 = got.astype(np.float64)
                        with np.errstate(invalid="ignore"):
                            d = np.abs(g64 - reference)
                        d[g64 == reference] = 0.0  # equal infinities agree
                        diff = float(np.max(d))
            if err is not None:
                print(f"size {n}: {err}", file=sys.stderr)
                ok = False
            elif diff > 1e-5 * FRAME_SIZE_M:
                print(f"size {n}: outputs disagree, max abs diff {diff:.3g} m", file=sys.stderr)
                ok = False
            ratio = worst = None
            if err is None and all(a > 0 for a in adit_times):
                ratios = [sc / a for sc, a in zip(scipy_times, adit_times)]
                ratio, worst = float(np.median(ratios)), min(ratios)
                scipy_ms, adit_ms = float(np.median(scipy_times)), float(np.median(adit_times))
            rows.append((n, kind, frame.size, float(np.mean(frame > 70)), scipy_ms, adit_ms, diff,
                         ratio, worst))

    print(f"{'kind':>12} {'size':>6} {'voxels':>9} {'occ':>5} {'scipy ms':>10} {'adit ms':>9} "
          f"{'ratio':>7} {'worst':>7} {'max|diff| m':>12}")
    for n, kind, voxels, occ, scipy_ms, adit_ms, diff, ratio, worst in rows:
        adit_text = f"{adit_ms:9.3f}" if adit_ms is not None else f"{'failed':>9}"
        ratio_text = f"{ratio:6.1f}x" if ratio else f"{'-':>7}"
        worst_text = f"{worst:6.1f}x" if worst else f"{'-':>7}"
        diff_text = f"{diff:12.3g}" if diff is not None else f"{'-':>12}"
        print(f"{kind or 'tunnel':>12} {n:>6} {voxels:>9} {occ:5.2f} {scipy_ms:10.2f} {adit_text} "
              f"{ratio_text} {worst_text} {diff_text}")
    if args.json:
        doc = [{"size": n, "kind": kind, "voxels": voxels, "occupied_fraction": occ,
                "scipy_ms": scipy_ms, "adit_ms": adit_ms, "ratio": ratio,
                "worst_round_ratio": worst, "max_abs_diff_m": diff}
               for n, kind, voxels, occ, scipy_ms, adit_ms, diff, ratio, worst in rows]
        try:
            with open(args.json, "w") as f:
                json.dump({"ok": ok, "repeat": args.repeat, "rounds": args.rounds, "rows": doc},
                          f, indent=1)
        except OSError as e:
            print(f"esdt_vs_scipy: --json {args.json}: {e}", file=sys.stderr)
            return 1
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
