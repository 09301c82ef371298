#!/usr/bin/env python3
"""Issue 14's two-process loop: `adit vehicle` (the simulator as its own process) and
`adit run --source dds` (the planner) on one DDS domain, as on a robot.

Cases:
  single          the small mine explored across two processes: 0 collisions, explored
                  >= 0.95, home; the planner exits 0 by itself after DONE, rejected nothing,
                  allocated nothing on its real-time threads after start.
  two-namespaces  two vehicle/planner pairs with different namespaces at once for
                  --max-time s: each planner hears its own vehicle only (accepted odometry
                  never exceeds what its vehicle published, nothing rejected), 0 collisions.
  soak            (a tool, not for CI) the single loop with `adit vehicle --malformed RATE`
                  beside it for --max-time s: nothing crashes, every malformed sample sent
                  is counted by the planner under its reason.

Usage: vehicle_loop.py --adit PATH --case CASE [--domain N] [--world W] [--max-time S]
                       [--malformed RATE] [--keep] [--px4] [--scan-hz H]
                       [--security DIR | --make-keys]

--security DIR runs both processes with DDS Security from the keystore DIR (identities
planner and vehicle); --make-keys makes a fresh one with `adit keys init` in the work
directory first. Either way both summaries must say "security": "on".
Exit status: 0 when every check passes, 1 otherwise (each failure printed), 2 bad usage.
Assertions are on behaviour (exit codes, counts, scores), never on timing.
"""

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


SHM = False  # --shm: iceoryx shared memory when a RouDi runs (else UDP, forced)


def env_for(domain):
    env = dict(os.environ)
    env.pop("CYCLONEDDS_URI", None)
    env["ROS_DOMAIN_ID"] = str(domain)
    if SHM:
        env.pop("ADIT_DDS_SHM", None)
    else:
        env["ADIT_DDS_SHM"] = "off"
    return env


def start(argv, env, log_path):
    log = open(log_path, "w")
    print("start: " + " ".join(argv), flush=True)
    return subprocess.Popen(argv, env=env, stdout=log, stderr=subprocess.STDOUT), log


def finish(proc, log, timeout, name):
    """Waits up to timeout s; then SIGINT, and SIGKILL 10 s later. Returns the exit code."""
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        print(f"{name}: still running after {timeout:.0f} s, sending SIGINT", flush=True)
        proc.send_signal(signal.SIGINT)
        try:
            return proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            return proc.wait()
    finally:
        log.close()


def load(path, name):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        check(False, f"{name} summary {path} readable ({e})")
        return {}


def show_log(path, lines=15):
    try:
        with open(path) as f:
            tail = f.readlines()[-lines:]
        print("".join("    | " + l for l in tail), end="", flush=True)
    except OSError:
        pass


def pair(args, work, ns, world, seed, max_time, malformed=0, domain=None):
    env = env_for(domain if domain is not None else args.domain)
    planner_json = os.path.join(work, f"planner-{ns}.json")
    vehicle_json = os.path.join(work, f"vehicle-{ns}.json")
    planner_cmd = [args.adit, "run", "--source", "dds", "--namespace", ns, "--summary", planner_json, "--quiet"]
    vehicle_cmd = [args.adit, "vehicle", "--world", world, "--seed", str(seed), "--namespace", ns,
                   "--summary", vehicle_json, "--max-time", str(max_time), "--quiet"]
    if args.px4:
        planner_cmd.append("--px4")
        vehicle_cmd.append("--px4")
    if args.security:
        planner_cmd += ["--security", args.security]
        vehicle_cmd += ["--security", args.security]
    if args.scan_hz:
        vehicle_cmd += ["--scan-hz", str(args.scan_hz)]
    if malformed:
        vehicle_cmd += ["--malformed", str(malformed)]
    planner, plog = start(planner_cmd, env, os.path.join(work, f"planner-{ns}.log"))
    vehicle, vlog = start(vehicle_cmd, env, os.path.join(work, f"vehicle-{ns}.log"))
    return dict(ns=ns, planner=planner, plog=plog, vehicle=vehicle, vlog=vlog,
                planner_json=planner_json, vehicle_json=vehicle_json, work=work, max_time=max_time)


def wait_pair(p, planner_exits_itself):
    vrc = finish(p["vehicle"], p["vlog"], p["max_time"] + 120, "vehicle " + p["ns"])
    if not planner_exits_itself:
        p["planner"].send_signal(signal.SIGINT)
    prc = finish(p["planner"], p["plog"], 30, "planner " + p["ns"])
    return vrc, prc


def case_single(args, work):
    p = pair(args, work, f"loop{os.getpid()}", args.world, 1, args.max_time)
    vrc, prc = wait_pair(p, planner_exits_itself=True)
    v = load(p["vehicle_json"], "vehicle")
    r = load(p["planner_json"], "planner")
    check(vrc == 0, f"vehicle exit 0 (DONE seen), got {vrc}")
    check(prc == 0, f"planner exit 0 by itself after DONE, got {prc}")
    if vrc != 0 or prc != 0:
        show_log(os.path.join(work, f"vehicle-{p['ns']}.log"))
        show_log(os.path.join(work, f"planner-{p['ns']}.log"))
    check(v.get("collisions") == 0, f"0 collisions, got {v.get('collisions')}")
    check(v.get("explored_fraction", 0) >= 0.95, f"explored >= 0.95, got {v.get('explored_fraction')}")
    check(v.get("returned_home") is True, f"home, got {v.get('returned_home')}")
    veh = r.get("vehicle", {})
    check(veh.get("rejected_total") == 0, f"planner rejected nothing from a good vehicle, got {veh.get('rejected')}")
    check(veh.get("last_state") == "done", f"planner's last state done, got {veh.get('last_state')}")
    # Every scan the vehicle sent went into the map (none lost at 40 Hz). With security the
    # vehicle's first scans go out while the authentication handshake is still on (no
    # matched reader yet, and the topics are volatile): up to one second of them may be lost.
    startup_loss = int(v.get("scan_hz", 10)) if args.security else 0
    sent, accepted = v.get("scans_published", 0), veh.get("scans_accepted", -1)
    check(sent - startup_loss <= accepted <= sent and veh.get("scans_backlog_lost") == 0,
          f"every scan accepted and mapped{f' (but up to {startup_loss} before the secure match)' if startup_loss else ''}: vehicle sent {v.get('scans_published')}, planner accepted "
          f"{veh.get('scans_accepted')}, backlog lost {veh.get('scans_backlog_lost')}, "
          f"mapped alone {r.get('map', {}).get('backlog_scans')}")
    check(r.get("heap_allocs_after_start") == 0,
          f"no heap allocation on the real-time threads after start, got {r.get('heap_allocs_after_start')}")
    want = "on" if args.security else "off"
    check(r.get("security") == want and v.get("security") == want,
          f"security {want} in both summaries, got planner {r.get('security')}, vehicle {v.get('security')}")
    print(f"figures: security {want}; vehicle {json.dumps({k: v.get(k) for k in ('exploration_time_s', 'distance_m', 'explored_fraction', 'min_clearance_m')})}; "
          f"planner transport {veh.get('transport')}, misses {r.get('misses')}, setpoint latency {veh.get('setpoint_latency_ms')}, "
          f"scan age {veh.get('scan_age_at_release_ms')}", flush=True)


def case_two_namespaces(args, work):
    base = f"ns{os.getpid()}"
    pairs = [pair(args, work, base + "a", args.world, 1, args.max_time),
             pair(args, work, base + "b", args.world, 2, args.max_time)]
    results = [wait_pair(p, planner_exits_itself=False) for p in pairs]
    # Both planners pin their real-time threads to the same cores by default: one of them
    # (the one that claimed them second) must say so.
    warned = 0
    for p in pairs:
        with open(os.path.join(work, f"planner-{p['ns']}.log")) as f:
            warned += "another adit planner runs real-time threads" in f.read()
    check(warned >= 1, f"a second planner on the same cores warns ({warned} of 2 logs say so)")
    for p, (vrc, prc) in zip(pairs, results):
        v = load(p["vehicle_json"], "vehicle " + p["ns"])
        r = load(p["planner_json"], "planner " + p["ns"])
        veh = r.get("vehicle", {})
        check(prc == 0, f"{p['ns']}: planner exit 0 on SIGINT, got {prc}")
        check(v.get("collisions") == 0, f"{p['ns']}: 0 collisions, got {v.get('collisions')}")
        published = v.get("odometry_published", 0)
        accepted = veh.get("odometry_accepted", -1)
        check(0 < accepted <= published,
              f"{p['ns']}: planner accepted {accepted} odometry samples, its own vehicle published {published}")
        check(veh.get("rejected_total") == 0, f"{p['ns']}: nothing rejected (no foreign samples), got {veh.get('rejected')}")
        check(v.get("setpoints_received", 0) > 0, f"{p['ns']}: the vehicle flew its own planner's setpoints")


def case_soak(args, work):
    p = pair(args, work, f"soak{os.getpid()}", args.world, 1, args.max_time, malformed=args.malformed)
    vrc, prc = wait_pair(p, planner_exits_itself=False)
    v = load(p["vehicle_json"], "vehicle")
    r = load(p["planner_json"], "planner")
    veh = r.get("vehicle", {})
    check(prc == 0, f"planner exit 0, got {prc}")
    check(vrc in (0, 1), f"vehicle exit 0 or 1 (time limit), got {vrc}")
    sent = v.get("malformed_sent", {})
    counted = veh.get("rejected", {})
    lost = veh.get("samples_lost", 0)
    # A best-effort sample DDS lost on the way is reported lost, not counted by reason.
    short = sum(max(0, n - counted.get(reason, 0)) for reason, n in sent.items())
    for reason, n in sorted(sent.items()):
        check(counted.get(reason, 0) >= n or short <= lost,
              f"malformed {reason}: sent {n}, planner counted {counted.get(reason)} (DDS reported {lost} lost)")
    check(v.get("collisions") == 0, f"0 collisions, got {v.get('collisions')}")
    print(f"figures: sent {sum(sent.values())} malformed, planner rejected {veh.get('rejected_total')}; "
          f"misses {r.get('misses')}, heap allocs {r.get('heap_allocs_after_start')}, "
          f"setpoint latency {veh.get('setpoint_latency_ms')}", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--adit", required=True)
    ap.add_argument("--case", required=True, choices=["single", "two-namespaces", "soak"])
    ap.add_argument("--domain", type=int, default=160)
    ap.add_argument("--world", default="small")
    ap.add_argument("--max-time", type=float, default=300.0)
    ap.add_argument("--malformed", type=int, default=20)
    ap.add_argument("--px4", action="store_true")
    ap.add_argument("--scan-hz", type=int, default=0, help="the vehicle's scan rate (default its own, 10)")
    ap.add_argument("--keep", action="store_true", help="keep the work directory")
    ap.add_argument("--shm", action="store_true", help="let adit use shared memory (start iox-roudi first)")
    ap.add_argument("--security", default="", help="DDS Security keystore (adit keys init DIR) for both processes")
    ap.add_argument("--make-keys", action="store_true", help="make a keystore with adit keys init in the work directory")
    args = ap.parse_args()
    global SHM
    SHM = args.shm
    if not os.access(args.adit, os.X_OK):
        print(f"vehicle_loop.py: --adit {args.adit}: not an executable", file=sys.stderr)
        return 2
    if args.security and args.make_keys:
        print("vehicle_loop.py: --security and --make-keys exclude each other", file=sys.stderr)
        return 2
    if (args.security or args.make_keys) and (args.shm or args.px4):
        print("vehicle_loop.py: --security/--make-keys: not with --shm or --px4 (adit refuses both)", file=sys.stderr)
        return 2
    work = tempfile.mkdtemp(prefix="adit-vehicle-loop-")
    if args.make_keys:
        args.security = os.path.join(work, "keys")
        rc = subprocess.call([args.adit, "keys", "init", args.security])
        if rc != 0:
            print(f"vehicle_loop.py: adit keys init {args.security} exited {rc}", file=sys.stderr)
            return 1
    try:
        {"single": case_single, "two-namespaces": case_two_namespaces, "soak": case_soak}[args.case](args, work)
    finally:
        if args.keep or failures:
            print(f"work directory kept: {work}", flush=True)
        else:
            shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f"{len(failures)} check(s) failed", flush=True)
        return 1
    print("all checks passed", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
