#!/usr/bin/env python3
"""Issue 17's malformed and hostile inputs, re-run against the adit program.

Each case runs one adit command and asserts what the README promises: the documented exit
code, one clear line on stderr (printable ASCII, naming the file or option), no partial or
temporary output file left behind, and, for the oversized inputs, a peak RSS under 100 MB
(the child's own ru_maxrss from wait4). Every JSON document adit writes on the way is
parsed with duplicate-key detection.

Usage: malformed_inputs.py --adit PATH [--keep] [-k SUBSTRING]
Exit status: 0 when every case passes, 1 otherwise (each failure is printed).
"""

import argparse
import json
import os
import resource
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib

RSS_LIMIT_KB = 100 * 1024

failures = []
passed = 0


def fail(case, why):
    failures.append(f"{case}: {why}")
    print(f"FAIL {case}: {why}", flush=True)


def run(argv, cwd, timeout=120, env=None, fsize=None, stop_after=None, stop_signal=signal.SIGINT):
    """Runs adit; returns (exit code, stdout, stderr, peak RSS kB, wall s)."""
    def limits():
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    full_env = dict(os.environ)
    full_env.setdefault("ADIT_NO_REALTIME", "1")
    if env:
        full_env.update(env)
    t0 = time.monotonic()
    p = subprocess.Popen(argv, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         env=full_env, preexec_fn=limits)
    if stop_after is not None:
        time.sleep(stop_after)
        p.send_signal(stop_signal)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        return -999, out.decode(errors="replace"), err.decode(errors="replace"), 0, timeout
    # communicate() reaped the child; its rusage is in RUSAGE_CHILDREN only in aggregate,
    # so the peak is read through wait4 below when possible (see run_rss).
    return p.returncode, out.decode(errors="replace"), err.decode(errors="replace"), 0, time.monotonic() - t0


def run_rss(argv, cwd, timeout=120, env=None):
    """Like run(), with the child's own peak RSS (kB) from wait4."""
    full_env = dict(os.environ)
    full_env.setdefault("ADIT_NO_REALTIME", "1")
    if env:
        full_env.update(env)
    out_path = os.path.join(cwd, ".rss_out")
    err_path = os.path.join(cwd, ".rss_err")
    t0 = time.monotonic()
    with open(out_path, "wb") as out_f, open(err_path, "wb") as err_f:
        p = subprocess.Popen(argv, cwd=cwd, stdout=out_f, stderr=err_f, env=full_env)
        deadline = time.monotonic() + timeout
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid != 0:
                break
            if time.monotonic() > deadline:
                p.kill()
                pid, status, usage = os.wait4(p.pid, 0)
                break
            time.sleep(0.01)
    p.returncode = os.waitstatus_to_exitcode(status)
    with open(out_path, errors="replace") as f:
        out = f.read()
    with open(err_path, errors="replace") as f:
        err = f.read()
    os.remove(out_path)
    os.remove(err_path)
    return p.returncode, out, err, usage.ru_maxrss, time.monotonic() - t0


def strict_json(text, where):
    def no_duplicates(pairs):
        seen = set()
        for k, _ in pairs:
            if k in seen:
                raise ValueError(f"duplicate key {k!r}")
            seen.add(k)
        return dict(pairs)
    return json.loads(text, object_pairs_hook=no_duplicates)


def check_json_file(case, path):
    try:
        with open(path) as f:
            return strict_json(f.read(), path)
    except Exception as e:  # noqa: BLE001 - any parse failure is the finding
        fail(case, f"{path}: not valid JSON without duplicate keys: {e}")
        return None


def leftovers(folder, stem):
    """Files in folder whose name contains stem (the target or its temporaries)."""
    return [n for n in os.listdir(folder) if stem in n]


def expect(case, rc, err, want_rc, *, names=(), rss=None, no_files=(), folder=None, max_s=None, wall=None):
    global passed
    ok = True
    if rc != want_rc:
        fail(case, f"exit {rc}, want {want_rc}; stderr: {err.strip()[:300]}")
        ok = False
    if want_rc == 2:
        lines = [l for l in err.splitlines() if l.strip()]
        if not lines:
            fail(case, "no error message on stderr")
            ok = False
        if any(ord(c) < 0x20 and c not in "\t" or ord(c) > 0x7e for c in err.replace("\n", "")):
            fail(case, f"stderr holds raw bytes: {err[:200]!r}")
            ok = False
        if "terminate called" in err or "bad_alloc" in err:
            fail(case, f"crashed: {err[:200]}")
            ok = False
    for n in names:
        if n not in err:
            fail(case, f"stderr does not name {n!r}: {err.strip()[:300]}")
            ok = False
    if rss is not None and rss > RSS_LIMIT_KB:
        fail(case, f"peak RSS {rss} kB over {RSS_LIMIT_KB} kB")
        ok = False
    for stem in no_files:
        left = leftovers(folder, stem)
        if left:
            fail(case, f"left behind {left}")
            ok = False
    if max_s is not None and wall is not None and wall > max_s:
        fail(case, f"took {wall:.1f} s, more than {max_s} s (a late check?)")
        ok = False
    if ok:
        passed += 1
        extra = f", peak RSS {rss // 1024} MB" if rss else ""
        print(f"ok   {case} (exit {rc}{extra})", flush=True)


def write(path, data):
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def npy_u8(path, ny, nx, fill=0):
    d = "{'descr': '|u1', 'fortran_order': False, 'shape': (%d, %d), }" % (ny, nx)
    total = (10 + len(d) + 1 + 63) // 64 * 64
    d = d + " " * (total - 10 - len(d) - 1) + "\n"
    body = bytearray([fill]) * (ny * nx)
    body[0] = 100
    write(path, b"\x93NUMPY\x01\x00" + len(d).to_bytes(2, "little") + d.encode() + bytes(body))


def png_grey(path, w, h):
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    c = zlib.compressobj(9)
    row = b"\x00" + b"\xff" * w
    data = b"".join(c.compress(row) for _ in range(h)) + c.flush()
    write(path, b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
          + chunk(b"IDAT", data) + chunk(b"IEND", b""))


def carmen(path, poses):
    lines = []
    for i, (x, y) in enumerate(poses):
        ranges = " ".join(["2.0"] * 180)
        lines.append(f"FLASER 180 {ranges} {x} {y} 0 {x} {y} 0 {i * 0.1:.1f} host {i * 0.1:.1f}")
    write(path, "\n".join(lines) + "\n")


MAP_YAML = ("image: m.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--adit", required=True)
    ap.add_argument("--keep", action="store_true", help="keep the scratch folder")
    ap.add_argument("-k", default="", help="only cases whose name contains this")
    a = ap.parse_args()
    adit = os.path.abspath(a.adit)
    d = tempfile.mkdtemp(prefix="adit-malformed-")
    want = lambda name: a.k in name  # noqa: E731

    # Fixtures.
    with open(os.path.join(d, "sparse3g"), "wb") as f:
        f.truncate(3 * 1024 ** 3)
    for name in ("big.npy", "big.txt", "big.toml", "big.log", "big.map"):
        os.link(os.path.join(d, "sparse3g"), os.path.join(d, name))
    png_grey(os.path.join(d, "huge.png"), 20000, 20000)
    write(os.path.join(d, "huge.yaml"), MAP_YAML.replace("m.pgm", "huge.png"))
    npy_u8(os.path.join(d, "in.npy"), 60, 80)
    write(os.path.join(d, "m.pgm"), b"P5\n4 3\n255\n" + bytes([0, 255, 255, 255] * 3))
    write(os.path.join(d, "good.yaml"), MAP_YAML)
    write(os.path.join(d, "forms.yaml"), "# map_server, as real map files are written\n"
          "image: \"m.pgm\"   # quoted\nresolution: 0.1\norigin:\n  - 0.0\n  - 0.0\n  - 0.0\n"
          "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    write(os.path.join(d, "m.map"), "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n")
    write(os.path.join(d, "wall.scen"), "version 1\n0\tm.map\t4\t3\t1\t1\t3\t2\t2.41421356\n")
    write(os.path.join(d, "ok.scen"), "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.41421356\n")
    garbage = bytes(range(256)) * 4
    for name in ("garbage.map", "garbage.3dmap", "garbage.toml", "garbage.txt", "garbage.log"):
        write(os.path.join(d, name), garbage)
    carmen(os.path.join(d, "small.log"), [(i * 0.1, 0.0) for i in range(20)])
    carmen(os.path.join(d, "far.log"), [(0.0, 0.0), (1e300, 0.0)])

    cases = []

    def case(name):
        def wrap(fn):
            cases.append((name, fn))
            return fn
        return wrap

    # --- Oversized inputs: refused before reading, in little memory.
    for cmd, file_name in ((["esdt", "big.npy", "out.npy"], "big.npy"), (["endpoint", "big.txt"], "big.txt"),
                           (["run", "--fast", "--config", "big.toml"], "big.toml"),
                           (["replay", "big.log", "--picture", "p.png"], "big.log"),
                           (["esdt", "big.map", "out.npy"], "big.map")):
        @case("oversized " + " ".join(cmd))
        def _(cmd=cmd, file_name=file_name, name="oversized " + " ".join(cmd)):
            rc, _, err, rss, wall = run_rss([adit] + cmd, d)
            expect(name, rc, err, 2, names=(file_name, "ADIT_MAX_INPUT_MB"), rss=rss, no_files=("out.npy", "p.png"),
                   folder=d, max_s=5, wall=wall)

    @case("20000x20000 PNG refused before decoding")
    def _():
        rc, _, err, rss, wall = run_rss([adit, "esdt", "huge.yaml", "out.npy"], d)
        expect("20000x20000 PNG refused before decoding", rc, err, 2, names=("huge.png", "20000 x 20000"), rss=rss,
               no_files=("out.npy",), folder=d, max_s=3, wall=wall)

    @case("20000x20000 PNG as a world")
    def _():
        rc, _, err, rss, wall = run_rss([adit, "run", "--fast", "--world", "huge.yaml"], d)
        expect("20000x20000 PNG as a world", rc, err, 2, names=("huge.png",), rss=rss, max_s=3, wall=wall)

    # --- Outputs: checked writes, nothing partial.
    @case("esdt OUT on /dev/full")
    def _():
        rc, _, err, _, _ = run([adit, "esdt", "in.npy", "/dev/full"], d)
        expect("esdt OUT on /dev/full", rc, err, 2, names=("/dev/full",))

    @case("esdt OUT on /dev/full (.npy name)")
    def _():
        os.symlink("/dev/full", os.path.join(d, "full.npy"))
        rc, _, err, _, _ = run([adit, "esdt", "in.npy", "full.npy"], d)
        expect("esdt OUT on /dev/full (.npy name)", rc, err, 2, names=("full.npy", "No space left"))

    @case("esdt OUT past a file-size limit")
    def _():
        rc, _, err, _, _ = run([adit, "esdt", "in.npy", "cut.npy"], d, fsize=4096)
        expect("esdt OUT past a file-size limit", rc, err, 2, names=("cut.npy",), no_files=("cut.npy",), folder=d)

    @case("esdt X.npy X.npy refuses to overwrite its input")
    def _():
        before = open(os.path.join(d, "in.npy"), "rb").read()
        rc, _, err, _, _ = run([adit, "esdt", "in.npy", "in.npy"], d)
        expect("esdt X.npy X.npy refuses to overwrite its input", rc, err, 2, names=("in.npy",))
        if open(os.path.join(d, "in.npy"), "rb").read() != before:
            fail("esdt X.npy X.npy", "the input was changed")

    @case("replay --picture past a file-size limit")
    def _():
        rc, _, err, _, _ = run([adit, "replay", "small.log", "--picture", "cut.png"], d, fsize=100)
        expect("replay --picture past a file-size limit", rc, err, 2, names=("cut.png",), no_files=("cut.png",),
               folder=d)

    @case("run --fast --summary /dev/full")
    def _():
        rc, _, err, _, _ = run([adit, "run", "--fast", "--max-time", "3", "--quiet", "--summary", "/dev/full"], d)
        expect("run --fast --summary /dev/full", rc, err, 2, names=("/dev/full",))

    @case("run --fast --summary past a file-size limit")
    def _():
        rc, _, err, _, _ = run([adit, "run", "--fast", "--max-time", "3", "--quiet", "--summary", "cut.json"], d,
                               fsize=64)
        expect("run --fast --summary past a file-size limit", rc, err, 2, names=("cut.json",),
               no_files=("cut.json",), folder=d)

    @case("run --trace /dev/full")
    def _():
        rc, _, err, _, _ = run([adit, "run", "--frames", "5", "--no-dds", "--quiet", "--trace", "/dev/full"], d)
        expect("run --trace /dev/full", rc, err, 2, names=("/dev/full",))

    @case("table --markdown /dev/full")
    def _():
        rc, _, err, _, _ = run([adit, "table", "--worlds", "forest", "--seeds", "1", "--max-time", "3",
                                "--markdown", "/dev/full"], d)
        expect("table --markdown /dev/full", rc, err, 2, names=("/dev/full",))

    # --- Early checks: nothing runs with a bad option.
    @case("run: unwritable --summary before the run")
    def _():
        rc, _, err, _, wall = run([adit, "run", "--frames", "600", "--no-dds", "--quiet", "--summary",
                                   "no/such/dir/s.json"], d)
        expect("run: unwritable --summary before the run", rc, err, 2, names=("--summary", "no/such/dir"),
               max_s=3, wall=wall)

    @case("table --worlds forest,bogus before flying forest")
    def _():
        rc, _, err, _, wall = run([adit, "table", "--worlds", "forest,bogus", "--seeds", "1"], d)
        expect("table --worlds forest,bogus before flying forest", rc, err, 2, names=("bogus", "small, subt"),
               max_s=3, wall=wall)

    @case("table --pictures DIR missing")
    def _():
        rc, _, err, _, wall = run([adit, "table", "--worlds", "forest", "--pictures", "no/such/dir"], d)
        expect("table --pictures DIR missing", rc, err, 2, names=("--pictures",), max_s=3, wall=wall)

    @case("table --markdown unwritable leaves nothing")
    def _():
        rc, _, err, _, wall = run([adit, "table", "--worlds", "forest", "--markdown", "no/such/t.md"], d)
        expect("table --markdown unwritable leaves nothing", rc, err, 2, names=("--markdown",), max_s=3, wall=wall)

    @case("profile --world bogus leaves no report directory")
    def _():
        rc, _, err, _, wall = run([adit, "profile", "--world", "bogus", "--out", "prof-bogus"], d)
        expect("profile --world bogus leaves no report directory", rc, err, 2, names=("bogus",), max_s=3,
               wall=wall, no_files=("prof-bogus",), folder=d)

    @case("run --world bogus lists the built-in worlds")
    def _():
        rc, _, err, _, _ = run([adit, "run", "--world", "bogus"], d)
        expect("run --world bogus lists the built-in worlds", rc, err, 2, names=("small, subt, office, forest",))

    # --- Interrupts: what was measured so far, marked interrupted.
    @case("SIGINT in run --fast writes the summary so far")
    def _():
        rc, _, err, _, _ = run([adit, "run", "--fast", "--world", "subt", "--quiet", "--summary", "int.json"], d,
                               stop_after=2.0)
        expect("SIGINT in run --fast writes the summary so far", rc, err, 0)
        j = check_json_file("SIGINT in run --fast", os.path.join(d, "int.json"))
        if j is not None and j.get("interrupted") is not True:
            fail("SIGINT in run --fast", f"interrupted is {j.get('interrupted')!r}")

    @case("SIGTERM in table writes the table so far")
    def _():
        rc, out, err, _, _ = run([adit, "table", "--worlds", "small,forest", "--seeds", "2", "--max-time", "40",
                                  "--markdown", "t.md"], d, stop_after=3.0, stop_signal=signal.SIGTERM)
        expect("SIGTERM in table writes the table so far", rc, err, 1)
        md = open(os.path.join(d, "t.md")).read() if os.path.exists(os.path.join(d, "t.md")) else ""
        if "Interrupted" not in md or "| small |" not in md:
            fail("SIGTERM in table", f"markdown: {md[:300]!r}")

    @case("SIGINT in profile marks the report interrupted")
    def _():
        rc, _, err, _, _ = run([adit, "profile", "--duration", "30", "--out", "prof"], d, stop_after=4.0)
        expect("SIGINT in profile marks the report interrupted", rc, err, 0)
        j = check_json_file("SIGINT in profile", os.path.join(d, "prof", "profile.json"))
        if j is not None and (j.get("interrupted") is not True or not j.get("duration_s", 99) < 30):
            fail("SIGINT in profile", f"interrupted {j.get('interrupted')!r}, duration_s {j.get('duration_s')!r}")
        check_json_file("SIGINT in profile (run summary)", os.path.join(d, "prof", "run_summary.json"))

    # --- The smaller ones.
    for text, what in (("0 0 0 0 0.1 2 5 -1\n", "negative range"), ("0 0 0 0 0 1 5\n", "angle_increment"),
                       ("0x10 0 0 0 0.1 1 5\n", "field x")):
        @case(f"scan file: {what}")
        def _(text=text, what=what):
            write(os.path.join(d, "s.txt"), text)
            rc, _, err, _, _ = run([adit, "endpoint", "s.txt"], d)
            expect(f"scan file: {what}", rc, err, 2, names=("s.txt:1:", what))

    for cmd in (["esdt", "garbage.map", "o.npy"], ["esdt", "garbage.3dmap", "o.npy"],
                ["run", "--fast", "--config", "garbage.toml"], ["endpoint", "garbage.txt"],
                ["replay", "garbage.log", "--picture", "g.png"]):
        @case("garbage, no raw bytes: " + " ".join(cmd))
        def _(cmd=cmd):
            rc, _, err, _, _ = run([adit] + cmd, d)
            expect("garbage, no raw bytes: " + " ".join(cmd), rc, err, 2, names=(cmd[-1] if cmd[0] != "esdt"
                                                                                   and cmd[0] != "replay"
                                                                                   else cmd[1],))

    @case("cannot open names the reason")
    def _():
        rc, _, err, _, _ = run([adit, "endpoint", "none.txt"], d)
        expect("cannot open names the reason", rc, err, 2, names=("none.txt", "No such file or directory"))

    @case("plan-bench: a start in a wall is bad input")
    def _():
        rc, _, err, _, _ = run([adit, "plan-bench", "m.map", "wall.scen"], d)
        expect("plan-bench: a start in a wall is bad input", rc, err, 2, names=("wall.scen", "blocked"))

    @case("replay: a CARMEN pose of 1e300")
    def _():
        rc, _, err, _, _ = run([adit, "replay", "far.log", "--picture", "far.png"], d)
        expect("replay: a CARMEN pose of 1e300", rc, err, 2, names=("far.log",))
        if "-2147483648" in err:
            fail("replay: a CARMEN pose of 1e300", err)

    @case("ADIT_NO_REALTIME=1 is not 'not permitted'")
    def _():
        rc, _, err, _, _ = run([adit, "run", "--frames", "3", "--no-dds", "--quiet"], d, env={"ADIT_NO_REALTIME": "1"})
        expect("ADIT_NO_REALTIME=1 is not 'not permitted'", rc, err, 0)
        if "not permitted" in err:
            fail("ADIT_NO_REALTIME=1", err.strip())

    @case("map_server YAML as real files write it")
    def _():
        rc, _, err, _, _ = run([adit, "esdt", "forms.yaml", "forms.npy"], d)
        expect("map_server YAML as real files write it", rc, err, 0)

    # --- Every JSON output, parsed with duplicate detection.
    @case("JSON outputs have no duplicate keys")
    def _():
        global passed
        n = len(failures)
        rc, _, err, _, _ = run([adit, "run", "--fast", "--max-time", "5", "--quiet", "--summary", "fast.json"], d)
        if rc != 0:
            fail("JSON: run --fast", err)
        check_json_file("JSON: run --fast", os.path.join(d, "fast.json"))
        rc, _, err, _, _ = run([adit, "run", "--frames", "10", "--no-dds", "--quiet", "--summary", "rt.json"], d)
        if rc != 0:
            fail("JSON: run", err)
        j = check_json_file("JSON: run", os.path.join(d, "rt.json"))
        if j is not None and not ("frames" in j and "loop_frames" in j and "world" in j):
            fail("JSON: run", "frames, loop_frames or world missing")
        rc, out, err, _, _ = run([adit, "plan-bench", "m.map", "ok.scen"], d)
        try:
            strict_json(out.strip().splitlines()[-1], "plan-bench")
        except Exception as e:  # noqa: BLE001
            fail("JSON: plan-bench", f"{e}: {out!r} {err!r}")
        rc, out, err, _, _ = run([adit, "esdt", "in.npy", "rep.npy", "--repeat", "3"], d)
        try:
            strict_json(out.strip().splitlines()[-1], "esdt --repeat")
        except Exception as e:  # noqa: BLE001
            fail("JSON: esdt --repeat", f"{e}: {out!r} {err!r}")
        if len(failures) == n:
            passed += 1
            print("ok   JSON outputs have no duplicate keys (run --fast, run, plan-bench, esdt --repeat; "
                  "profile.json and its run summary above)", flush=True)

    for name, fn in cases:
        if want(name):
            fn()
    # No temporary file of any writer survives any case.
    temps = [n for n in os.listdir(d) if ".tmp-" in n or ".check-" in n]
    if temps:
        fail("temporaries", f"left behind: {temps}")
    print(f"malformed_inputs: {passed} passed, {len(failures)} failed (scratch {d})", flush=True)
    if not a.keep:
        shutil.rmtree(d, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
