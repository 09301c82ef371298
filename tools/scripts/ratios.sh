#!/bin/bash
# The side-by-side ratio table (issue 6): every pair timed in the same run, one table.
#
#   tools/scripts/ratios.sh [--build DIR] [--quick] [--duration S] [--markdown PATH] [--keep DIR]
#
# Needs an existing Release build with the targets adit and adit_bench (it builds nothing):
#   cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release && cmake --build build/release -j2 \
#     --target adit adit_bench
# and /usr/bin/python3 with numpy + scipy, cyclictest (rt-tests), the Moving AI data under
# $ADIT_SHARED_DATA_DIR (or adit_bench's compiled-in default ../shared/data).
#
# Runs, one after the other:
#   1. tools/scripts/esdt_vs_scipy.py at 50^3 and 100^3: signed EDT vs scipy.ndimage
#      distance_transform_edt (medians over --repeat runs; the outputs are compared), on the
#      tunnel frame and then on every synthetic frame kind (`adit esdt --list-kinds`); the
#      worst kind of each size is also held to issue 15's bound (50^3 <= 1 ms, 100^3 <= 8 ms).
#   2. adit_bench --benchmark_filter=AstarVsBgl, then =Handoff, --benchmark_format=json:
#      AstarStage vs boost::astar_search on the same Moving AI queries (path lengths must be
#      identical), FrameRing vs boost::lockfree::spsc_queue hand-off latency (one
#      benchmark a placement, both sides in alternating rounds; ratio = boost/ring).
#   3. adit profile --cyclictest --duration S (default 60 s, --quick 15 s): release jitter
#      vs cyclictest on the same core and priority at the same time.
# Then prints one table: pair, adit, reference, ratio, target, met; with --markdown the same
# table as Markdown. Ratios: speed rows are reference/adit (bigger is better), the jitter
# row is adit/cyclictest (smaller is better). Exit 0 when every step ran and every target
# was met, 1 when a target was missed or a step failed, 2 on usage errors.
set -u

usage() {
  sed -n '2,26p' "$0" | sed 's/^# \{0,1\}//'
}

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$root/build/release"
quick=0
duration=""
markdown=""
keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --quick) quick=1; shift ;;
    --build|--duration|--markdown|--keep)
      if [ $# -lt 2 ]; then echo "ratios.sh: $1 needs a value (see --help)" >&2; exit 2; fi
      case "$1" in
        --build) build="$2" ;;
        --duration) duration="$2" ;;
        --markdown) markdown="$2" ;;
        --keep) keep="$2" ;;
      esac
      shift 2 ;;
    *) echo "ratios.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [ -z "$duration" ]; then
  if [ "$quick" = 1 ]; then duration=15; else duration=60; fi
fi
case "$duration" in
  ''|*[!0-9.]*|*.*.*|.) echo "ratios.sh: --duration '$duration': expected seconds > 0" >&2; exit 2 ;;
esac
adit="$build/bin/adit"
bench="$build/bin/adit_bench"
py=/usr/bin/python3
for f in "$adit" "$bench"; do
  if [ ! -x "$f" ]; then
    echo "ratios.sh: $f: not built. Build the release tree first:" >&2
    echo "  cmake -S $root -B $build -DCMAKE_BUILD_TYPE=Release && cmake --build $build -j2 --target adit adit_bench" >&2
    exit 2
  fi
done
if [ ! -x "$py" ]; then echo "ratios.sh: $py not found (needs numpy and scipy)" >&2; exit 2; fi
if [ -n "$markdown" ] && ! touch "$markdown" 2>/dev/null; then
  echo "ratios.sh: --markdown $markdown: cannot write" >&2; exit 2
fi

if [ -n "$keep" ]; then
  work="$keep"
  mkdir -p "$work" || { echo "ratios.sh: --keep $work: cannot create" >&2; exit 2; }
else
  work="$(mktemp -d "${TMPDIR:-/tmp}/adit_ratios.XXXXXX")" || exit 2
fi
if [ "$quick" = 1 ]; then repeat=5; min_time=0.2; reps=2; else repeat=11; min_time=0.5; reps=5; fi
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
status=0

echo "== 1/3 signed EDT vs scipy (repeat $repeat)" >&2
"$py" "$here/esdt_vs_scipy.py" --adit "$adit" --sizes 50 100 --repeat "$repeat" \
  --json "$work/esdt.json" >&2 || status=1
"$py" "$here/esdt_vs_scipy.py" --adit "$adit" --sizes 50 100 --repeat "$repeat" --kinds all \
  --json "$work/esdt_kinds.json" >&2 || status=1

echo "== 2/3 adit_bench: A* vs Boost Graph, hand-off vs boost spsc_queue" >&2
# Two invocations, each bounded: a hung pair (the hand-off threads run at SCHED_FIFO) loses
# only its own rows.
# The A* pairs: $reps repetitions in random interleaved order, the fastest of each kept, so
# that a slow spell of this shared machine does not land on one side only.
timeout 1800 "$bench" --benchmark_filter='AstarVsBgl' --benchmark_format=json \
  --benchmark_min_time="$min_time" --benchmark_repetitions="$reps" \
  --benchmark_enable_random_interleaving=true > "$work/bench.json" 2> "$work/bench.err" || status=1
timeout 300 "$bench" --benchmark_filter='Handoff' --benchmark_format=json \
  > "$work/handoff.json" 2>> "$work/bench.err" || status=1
grep -v '^\*\*\*WARNING\*\*\*' "$work/bench.err" >&2

echo "== 3/3 adit profile --cyclictest --duration $duration" >&2
"$adit" profile --cyclictest --duration "$duration" --out "$work/profile" >&2 || status=1
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"

"$py" - "$work" "$markdown" "$load_before" "$load_after" "$duration" <<'EOF' || status=1
import json, math, os, sys

work, markdown, load_before, load_after, duration = sys.argv[1:6]
rows = []  # (pair, adit, reference, ratio, target, met)
problems = []


def load(name):
    path = os.path.join(work, name)
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        problems.append(f"{path}: {e}")
        return None
    try:
        return json.loads(text)
    except ValueError as e:
        # A killed or timed-out adit_bench leaves its JSON unterminated: keep the runs that
        # were written completely.
        cut = text.rfind("\n    }")
        if cut >= 0:
            try:
                doc = json.loads(text[:cut + 6] + "\n  ]\n}")
                problems.append(f"{path}: truncated ({e}); kept {len(doc.get('benchmarks', []))} runs")
                return doc
            except ValueError:
                pass
        problems.append(f"{path}: {e}")
        return None


def fmt_ratio(r):
    return "-" if r is None or not math.isfinite(r) else f"{r:.2f}x"


# 1. signed EDT vs scipy
def edt_row(label, r):
    ratio = r["ratio"]
    agree = r["max_abs_diff_m"] is not None and r["max_abs_diff_m"] <= 5e-5
    rows.append((label, f"{r['adit_ms']:.2f} ms" if r["adit_ms"] else "failed",
                 f"{r['scipy_ms']:.2f} ms", fmt_ratio(ratio), ">= 25x",
                 "yes" if ratio is not None and ratio >= 25 and agree else
                 ("no (outputs differ)" if not agree else "no")))


esdt = load("esdt.json")
for r in (esdt or {}).get("rows", []):
    edt_row(f"signed EDT {r['size']}^3 vs scipy edt (median of {esdt.get('rounds', 1)} paired rounds of {esdt['repeat']})", r)

# 1b. every frame kind: each held to >= 25x, and the worst kind of a size to the time bound.
kinds = load("esdt_kinds.json")
worst = {}
for r in (kinds or {}).get("rows", []):
    edt_row(f"signed EDT {r['size']}^3, kind {r['kind']} ({r['occupied_fraction']:.0%} occ) vs scipy", r)
    if r["adit_ms"] and (r["size"] not in worst or r["adit_ms"] > worst[r["size"]]["adit_ms"]):
        worst[r["size"]] = r
for size, bound in ((50, 1.0), (100, 8.0)):
    r = worst.get(size)
    if r is None:
        continue
    rows.append((f"signed EDT {size}^3, worst kind ({r['kind']})", f"{r['adit_ms']:.2f} ms", "-", "-",
                 f"<= {bound:g} ms", "yes" if r["adit_ms"] <= bound else "no"))

# 2. adit_bench pairs
bench = load("bench.json")
handoff = load("handoff.json")
runs = {}


def err(b):
    return b is None or b.get("error_occurred")


for b in (bench or {}).get("benchmarks", []) + (handoff or {}).get("benchmarks", []):
    if b.get("run_type", "iteration") != "iteration":
        continue
    # Repetitions share a name: keep the fastest (an errored one only when nothing ran).
    old = runs.get(b["name"])
    if old is None or (err(old) and not err(b)) or (
            not err(b) and b.get("cpu_time", 0) < old.get("cpu_time", 0)):
        runs[b["name"]] = b

tot_adit = tot_bgl = 0.0
log_ratio_sum = 0.0
all_same = True
astar_rows = 0
for name, b in sorted(runs.items()):
    if not name.startswith("BM_AstarVsBgl_Adit/"):
        continue
    arg = name.split("/", 1)[1]
    g = runs.get("BM_AstarVsBgl_Boost/" + arg)
    if err(b) or err(g):
        msg = (b or {}).get("error_message") or (g or {}).get("error_message") or "missing"
        rows.append((f"A* vs BGL astar_search (map {arg})", "skipped", "skipped", "-", ">= 3x",
                     f"no ({msg})"))
        continue
    astar_rows += 1
    # cpu_time: the machine is shared; the thread's own CPU time is the fairer measure.
    a_ms, g_ms = b["cpu_time"], g["cpu_time"]
    q = int(b.get("queries", 0))
    mism = int(b.get("length_mismatches", 0))
    same = mism == 0
    all_same &= same
    tot_adit += a_ms
    tot_bgl += g_ms
    ratio = g_ms / a_ms if a_ms > 0 else None
    if ratio:
        log_ratio_sum += math.log(ratio)
    rows.append((f"A* vs BGL astar_search, {b.get('label', arg)} ({q} q, "
                 f"{mism} length mismatches, max|d| {b.get('max_abs_diff', 0):.1e})",
                 f"{b.get('us_per_query', 0):.1f} us/q", f"{g.get('us_per_query', 0):.1f} us/q",
                 fmt_ratio(ratio), ">= 3x, same lengths",
                 "yes" if ratio is not None and ratio >= 3 and same else "no"))
if astar_rows > 1:
    ratio = tot_bgl / tot_adit if tot_adit > 0 else None
    rows.append(("A* vs BGL astar_search, all maps (total time)", f"{tot_adit:.1f} ms",
                 f"{tot_bgl:.1f} ms", fmt_ratio(ratio), ">= 3x, same lengths",
                 "yes" if ratio is not None and ratio >= 3 and all_same else "no"))
    geo = math.exp(log_ratio_sum / astar_rows)
    rows.append((f"A* vs BGL astar_search, geometric mean of the {astar_rows} maps' ratios", "-", "-",
                 fmt_ratio(geo), ">= 3x, same lengths", "yes" if geo >= 3 and all_same else "no"))
if not astar_rows and bench is not None:
    problems.append("no A* vs BGL results in bench.json")

# One benchmark a placement times both sides in alternating rounds (bench/handoff_bench.cpp):
# the consumer sleeping between hand-offs (the pipeline's case, mostly the futex wake-up) on
# the same or the other CPU, and spinning on the other CPU (the structures alone).
for name, where in (("BM_HandoffRingVsBoost/0", "same CPU"),
                    ("BM_HandoffRingVsBoost/1", "other CPU"),
                    ("BM_HandoffSpinRingVsBoost", "other CPU, consumer spinning")):
    h = runs.get(name + "/iterations:1/real_time")
    if err(h) or "ring_p50_us" not in h:
        msg = (h or {}).get("error_message") or "missing"
        rows.append((f"hand-off vs boost spsc_queue ({where})", "missing", "missing", "-",
                     ">= 1x", f"no ({msg})"))
        continue
    n = int(h.get("ring_handoffs", 0))
    rounds = int(h.get("rounds", 0))
    for pct in ("p50", "p99"):
        f, s = h[f"ring_{pct}_us"], h[f"boost_{pct}_us"]
        ratio = s / f if f > 0 else None
        # The per-round figures say whether a difference is systematic: the median over
        # rounds of boost - ring, and how many rounds each side won.
        extra = (f", won ring/boost {int(h.get(f'ring_{pct}_wins', 0))}/"
                 f"{int(h.get(f'boost_{pct}_wins', 0))}")
        rows.append((f"hand-off vs boost spsc_queue, {where}, {pct} ({n} each in {rounds} "
                     f"rounds; median round boost-ring {h.get(f'round_{pct}_diff_us', 0):+.2f} us"
                     f"{extra})",
                     f"{f:.2f} us", f"{s:.2f} us", fmt_ratio(ratio), ">= 1x",
                     "yes" if ratio is not None and ratio >= 1 else "no"))

# 3. jitter vs cyclictest
prof = load(os.path.join("profile", "profile.json"))
if prof is not None:
    ct = prof.get("cyclictest") or {}
    jr = prof.get("jitter_ratio") or {}
    if "latency_us" not in ct:
        rows.append(("release jitter p99.9 vs cyclictest", "-", "-", "-", "<= 1.2x",
                     f"no ({ct.get('error', 'no cyclictest result')})"))
    else:
        for key, jkey, what in (("p999", "jitter_us", "all wake-ups"),
                                ("p999_after_first_frame", "jitter_us_after_first_frame",
                                 "after the first frame")):
            ratio = jr.get(key)
            ratio = ratio if isinstance(ratio, (int, float)) else None
            rows.append((f"release jitter p99.9 vs cyclictest ({what}, {duration} s)",
                         f"{prof[jkey]['p999']:.1f} us", f"{ct['latency_us']['p999']:.1f} us",
                         fmt_ratio(ratio), "<= 1.2x",
                         "yes" if ratio is not None and ratio <= 1.2 else "no"))

head = ("pair", "adit", "reference", "ratio", "target", "met")
widths = [max(len(str(r[i])) for r in rows + [head]) for i in range(6)]
line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()
print(line(head))
print("  ".join("-" * w for w in widths))
for r in rows:
    print(line(r))
note = (f"load average (1/5/15 min) before {load_before}, after {load_after}; "
        f"speed ratios = reference/adit, jitter ratio = adit/cyclictest; raw results in {work}")
print(note)
for p in problems:
    print("problem:", p, file=sys.stderr)
if markdown:
    with open(markdown, "w") as f:
        f.write("| " + " | ".join(head) + " |\n|" + "---|" * 6 + "\n")
        for r in rows:
            f.write("| " + " | ".join(str(c).replace("|", "/") for c in r) + " |\n")
        f.write("\n" + note + "\n")
met = rows and all(r[5] == "yes" for r in rows)
sys.exit(0 if met and not problems else 1)
EOF
exit $status
