#!/usr/bin/env python3
"""Stage costs on the frames of real flights (issue 15): every world and map flown in fast
mode at each resolution, the CPU time of every frame stage over all of its frames (the
summary's `stage_ms`, by thread CPU time, so a busy machine does not inflate it), and one
table per resolution with the worst world of each stage beside the typical (median) one.

  tools/scripts/stage_costs.py [--adit PATH] [--worlds LIST] [--maps DIR]
                               [--resolutions 0.1,0.05] [--max-time S] [--jobs J]
                               [--markdown PATH] [--keep DIR]

  --adit PATH        the adit binary (default build/release/bin/adit)
  --worlds LIST      built-in worlds, comma-separated (default small,subt,office,forest)
  --maps DIR         also every map_server .yaml of DIR (default ../shared/data/occmaps
                     beside the repository, when it exists; "none" for no maps)
  --resolutions L    frame voxel edges (default 0.1,0.05)
  --max-time S       simulated seconds per flight (default 300: the stage costs settle long
                     before an exploration ends)
  --jobs J           flights at the same time, 1..2 (default 1)
  --markdown PATH    also write the tables as Markdown
  --keep DIR         keep every flight's summary JSON in DIR

Prints, per resolution, one row per world (frames, then p50 / p99 / max ms of each stage)
and the rows "typical (median)" and "worst" per column. Exit 0 when every flight ran, 1
when one failed (its stderr is printed), 2 on usage errors.
"""
import argparse
import concurrent.futures
import json
import os
import statistics
import subprocess
import sys
import tempfile

STAGES = ["map", "threshold", "esdt", "endpoint", "astar"]


def fail_usage(msg):
    print(f"stage_costs.py: {msg}", file=sys.stderr)
    sys.exit(2)


def fly(adit, world, res, max_time, out_dir):
    name = os.path.splitext(os.path.basename(world))[0]
    summary = os.path.join(out_dir, f"{name}_{res}.json")
    cmd = [adit, "run", "--fast", "--no-dds", "--quiet", "--world", world, "--resolution", str(res),
           "--max-time", str(max_time), "--summary", summary]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        return name, res, None, f"{' '.join(cmd)}: exit {proc.returncode}: {proc.stderr.strip()}"
    with open(summary) as f:
        return name, res, json.load(f), None


def table(rows, res):
    head = ["world", "frames"] + [f"{s} p50/p99/max" for s in STAGES] + ["A* exp max", "partial"]
    lines = [head]
    for name, d in rows:
        st = d["stage_ms"]
        lines.append([name, str(d["frames"])] +
                     ["%.2f / %.2f / %.2f" % (st[s]["p50"], st[s]["p99"], st[s]["max"]) for s in STAGES] +
                     ["%d" % d["astar_expansions"]["max"], str(d["plan_status"]["partial"])])
    for label, pick in (("typical (median)", statistics.median), ("worst", max)):
        row = [label, ""]
        for s in STAGES:
            row.append("%.2f / %.2f / %.2f" % tuple(
                pick([d["stage_ms"][s][q] for _, d in rows]) for q in ("p50", "p99", "max")))
        row.append("%d" % pick([d["astar_expansions"]["max"] for _, d in rows]))
        row.append(str(pick([d["plan_status"]["partial"] for _, d in rows])))
        lines.append(row)
    worst_world = {s: max(rows, key=lambda r: r[1]["stage_ms"][s]["p99"])[0] for s in STAGES}
    note = "worst p99 by stage: " + ", ".join(f"{s} {worst_world[s]}" for s in STAGES)
    return head, lines, f"resolution {res} m (CPU ms per frame)", note


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument("--adit", default=os.path.join(root, "build", "release", "bin", "adit"))
    p.add_argument("--worlds", default="small,subt,office,forest")
    p.add_argument("--maps", default=os.path.join(os.path.dirname(root), "shared", "data", "occmaps"))
    p.add_argument("--resolutions", default="0.1,0.05")
    p.add_argument("--max-time", type=float, default=300.0)
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--markdown")
    p.add_argument("--keep")
    p.add_argument("-h", "--help", action="store_true")
    try:
        a = p.parse_args()
    except SystemExit:
        sys.exit(2)
    if a.help:
        print(__doc__.strip())
        return 0
    if not os.access(a.adit, os.X_OK):
        fail_usage(f"--adit {a.adit}: not an executable (build it: cmake --build --preset release --target adit)")
    if a.jobs not in (1, 2):
        fail_usage(f"--jobs {a.jobs}: must be 1 or 2")
    if not (0.0 < a.max_time <= 1e6):
        fail_usage(f"--max-time {a.max_time}: must be in (0, 1e6]")
    try:
        resolutions = [float(r) for r in a.resolutions.split(",")]
    except ValueError:
        fail_usage(f"--resolutions {a.resolutions}: not a comma-separated list of numbers")
    worlds = [w for w in a.worlds.split(",") if w]
    if a.maps != "none" and os.path.isdir(a.maps):
        worlds += sorted(os.path.join(a.maps, f) for f in os.listdir(a.maps) if f.endswith((".yaml", ".yml")))
    elif a.maps != "none" and "--maps" in sys.argv:
        fail_usage(f"--maps {a.maps}: not a folder")
    if not worlds:
        fail_usage("no world to fly")
    out_dir = a.keep or tempfile.mkdtemp(prefix="adit_stage_costs_")
    os.makedirs(out_dir, exist_ok=True)

    results, errors = {}, []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        jobs = [pool.submit(fly, a.adit, w, r, a.max_time, out_dir) for r in resolutions for w in worlds]
        for n, job in enumerate(concurrent.futures.as_completed(jobs), 1):
            name, res, d, err = job.result()
            print(f"stage_costs: {n}/{len(jobs)} {name} at {res} m {'FAILED' if err else 'done'}", file=sys.stderr)
            if err:
                errors.append(err)
            else:
                results.setdefault(res, []).append((name, d))

    md = []
    for res in resolutions:
        rows = sorted(results.get(res, []))
        if not rows:
            continue
        head, lines, title, note = table(rows, res)
        widths = [max(len(l[i]) for l in lines) for i in range(len(head))]
        print(f"\n{title}")
        for l in lines:
            print("  ".join(c.ljust(w) for c, w in zip(l, widths)))
        print(note)
        md += [f"**{title}**", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        md += ["| " + " | ".join(l) + " |" for l in lines[1:]] + ["", note, ""]
    for e in errors:
        print(e, file=sys.stderr)
    if a.markdown:
        tmp = a.markdown + ".tmp"
        try:
            with open(tmp, "w") as f:
                f.write("\n".join(md) + "\n")
            os.replace(tmp, a.markdown)
        except OSError as e:
            print(f"stage_costs.py: --markdown {a.markdown}: {e.strerror}", file=sys.stderr)
            return 1
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
