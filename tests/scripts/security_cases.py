#!/usr/bin/env python3
"""Issue 18's DDS Security across processes: who hears whom when adit runs with --security.

Each case makes its keystores with `adit keys init` in a temporary directory and uses its
own DDS domain (--domain, default 171). Cases:
  telemetry     a secured planner (adit run --security K): the secured monitor receives its
                telemetry; an open monitor on the same domain receives nothing.
  other-ca      a participant whose certificate comes from another CA (keystore O): its
                monitor receives nothing from a planner of K (a monitor of K, beside it,
                does), and a vehicle of O never gets its odometry to a planner of K.
  fake-vehicle  a secured vehicle/planner pair (K) and an open pair, same domain, same
                namespace: the secured planner uses only its own vehicle's odometry and
                the secured vehicle flies only its own planner's setpoints (counts never
                exceed what the partner sent, nothing rejected), and the reverse.
  bad-files     damaged, foreign, missing keystore files: adit run/vehicle/monitor/soak
                exit 2 naming the file; --security --px4 exits 2; keys init refuses an
                existing keystore.

Usage: security_cases.py --adit PATH --case CASE [--domain N] [--keep]
Exit status: 0 when every check passes, 1 otherwise (each failure printed), 2 bad usage.
Assertions are on behaviour (exit codes, counts), never on timing.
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


class Ctx:
    def __init__(self, adit, work, domain):
        self.adit, self.work, self.domain = adit, work, domain
        self.env = dict(os.environ)
        for k in ("CYCLONEDDS_URI", "ADIT_SECURITY"):
            self.env.pop(k, None)
        self.env["ROS_DOMAIN_ID"] = str(domain)
        self.env["ADIT_DDS_SHM"] = "off"

    def path(self, name):
        return os.path.join(self.work, name)

    def keys(self, name):
        d = self.path(name)
        if not os.path.isdir(d):
            rc = subprocess.call([self.adit, "keys", "init", d], env=self.env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            check(rc == 0, f"adit keys init {name} exit 0, got {rc}")
        return d

    def start(self, name, args):
        log = open(self.path(name + ".log"), "w")
        out = open(self.path(name + ".out"), "w")
        print(f"start {name}: adit " + " ".join(args), flush=True)
        p = subprocess.Popen([self.adit] + args, env=self.env, stdout=out, stderr=log)
        p.files = (log, out)
        p.name = name
        return p

    def finish(self, p, timeout, interrupt=False):
        if interrupt and p.poll() is None:
            p.send_signal(signal.SIGINT)
        try:
            rc = p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            print(f"{p.name}: still running after {timeout} s, SIGINT", flush=True)
            p.send_signal(signal.SIGINT)
            try:
                rc = p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                rc = p.wait()
        for f in p.files:
            f.close()
        return rc

    def text(self, name, ext="log"):
        try:
            with open(self.path(f"{name}.{ext}")) as f:
                return f.read()
        except OSError:
            return ""

    def summary(self, name):
        try:
            with open(self.path(name + ".json")) as f:
                return json.load(f)
        except (OSError, ValueError) as e:
            check(False, f"{name} summary readable ({e})")
            return {}

    def monitor_summary(self, name):
        for line in reversed(self.text(name, "out").splitlines()):
            try:
                d = json.loads(line)
            except ValueError:
                continue
            if d.get("type") == "summary":
                return d
        check(False, f"{name}: a summary line on stdout")
        return {}

    def run(self, args):
        r = subprocess.run([self.adit] + args, env=self.env, capture_output=True, text=True, timeout=60)
        return r.returncode, r.stderr


def received(m):
    return m.get("stats", 0) + m.get("misses", 0) + m.get("plans", 0)


def monitor_args(seconds, keys=None):
    a = ["monitor", "--json", "--duration", str(seconds)]
    return a + (["--security", keys] if keys else [])


def case_telemetry(c):
    k = c.keys("keys")
    planner = c.start("planner", ["run", "--security", k, "--duration", "30", "--quiet",
                                  "--summary", c.path("planner.json")])
    time.sleep(1.0)
    secured = c.start("monitor_secured", monitor_args(12, k))
    open_ = c.start("monitor_open", monitor_args(12))
    rs, ro = c.finish(secured, 60), c.finish(open_, 60)
    c.finish(planner, 30, interrupt=True)
    ms, mo = c.monitor_summary("monitor_secured"), c.monitor_summary("monitor_open")
    check(rs == 0 and ro == 0, f"both monitors exit 0, got {rs}, {ro}")
    check(ms.get("security") == "on" and ms.get("stats", 0) > 0 and ms.get("plans", 0) > 0,
          f"the secured monitor receives the planner's telemetry: {ms}")
    check(ms.get("malformed", 1) == 0 and ms.get("invalid", 1) == 0, "and every sample of it is valid")
    check(mo.get("security") == "off" and received(mo) == 0,
          f"the open monitor on the same domain receives nothing: {mo}")
    p = c.summary("planner")
    check(p.get("security") == "on", f"planner summary says security on, got {p.get('security')}")
    check("shared memory off (DDS Security" in c.text("planner"), "the planner says shared memory is off for security")


def case_other_ca(c):
    k, o = c.keys("keys"), c.keys("other")
    planner = c.start("planner", ["run", "--security", k, "--duration", "30", "--quiet",
                                  "--summary", c.path("planner.json")])
    dds_planner = c.start("dds_planner", ["run", "--source", "dds", "--namespace", "oca", "--security", k])
    time.sleep(1.0)
    own = c.start("monitor_same_ca", monitor_args(12, k))
    foreign = c.start("monitor_other_ca", monitor_args(12, o))
    vehicle = c.start("vehicle_other_ca", ["vehicle", "--namespace", "oca", "--security", o, "--max-time", "12",
                                           "--quiet", "--summary", c.path("vehicle_other_ca.json")])
    rm_own, rm_foreign = c.finish(own, 60), c.finish(foreign, 60)
    rv = c.finish(vehicle, 60)
    rp = c.finish(dds_planner, 30, interrupt=True)
    c.finish(planner, 30, interrupt=True)
    m_own, m_foreign = c.monitor_summary("monitor_same_ca"), c.monitor_summary("monitor_other_ca")
    check(rm_own == 0 and rm_foreign == 0, f"both monitors exit 0 (their files are valid), got {rm_own}, {rm_foreign}")
    check(m_own.get("stats", 0) > 0, f"a monitor of the planner's CA receives its telemetry: {m_own}")
    check(m_foreign.get("security") == "on" and received(m_foreign) == 0,
          f"a monitor certified by another CA receives nothing: {m_foreign}")
    v = c.summary("vehicle_other_ca")
    check(rv == 1 and v.get("odometry_published", 0) > 0,
          f"the other CA's vehicle published odometry and ran to --max-time (exit 1), got {rv}, "
          f"{v.get('odometry_published')} odometry")
    check(v.get("setpoints_received", -1) == 0 and v.get("statuses_received", -1) == 0,
          f"it never heard the planner: setpoints {v.get('setpoints_received')}, statuses {v.get('statuses_received')}")
    log = c.text("dds_planner")
    check(rp == 0 and "first odometry" not in log and "stopped while waiting for odometry" in log,
          f"the planner never took its odometry (exit {rp}, still waiting when stopped)")


def case_fake_vehicle(c):
    k = c.keys("keys")
    ns = "fv"
    sp = c.start("planner_secured", ["run", "--source", "dds", "--namespace", ns, "--security", k, "--quiet",
                                     "--summary", c.path("planner_secured.json")])
    op = c.start("planner_open", ["run", "--source", "dds", "--namespace", ns, "--quiet",
                                  "--summary", c.path("planner_open.json")])
    sv = c.start("vehicle_secured", ["vehicle", "--namespace", ns, "--security", k, "--max-time", "25", "--quiet",
                                     "--summary", c.path("vehicle_secured.json")])
    ov = c.start("vehicle_open", ["vehicle", "--namespace", ns, "--seed", "2", "--max-time", "25", "--quiet",
                                  "--summary", c.path("vehicle_open.json")])
    rsv, rov = c.finish(sv, 90), c.finish(ov, 90)
    rsp, rop = c.finish(sp, 30, interrupt=True), c.finish(op, 30, interrupt=True)
    check(rsp == 0 and rop == 0, f"both planners exit 0 on SIGINT, got {rsp}, {rop}")
    check(rsv in (0, 1) and rov in (0, 1), f"both vehicles ran (exit 0 or 1), got {rsv}, {rov}")
    P, Q = c.summary("planner_secured"), c.summary("planner_open")
    V, W = c.summary("vehicle_secured"), c.summary("vehicle_open")
    pv, qv = P.get("vehicle", {}), Q.get("vehicle", {})
    check(P.get("security") == "on" and V.get("security") == "on" and Q.get("security") == "off"
          and W.get("security") == "off", "security on for the secured pair, off for the open one")
    for planner, vehicle, pname, vname in ((pv, V, "secured planner", "secured vehicle"),
                                           (qv, W, "open planner", "open vehicle")):
        got, sent = planner.get("odometry_accepted", -1), vehicle.get("odometry_published", 0)
        check(0 < got <= sent, f"{pname} took {got} odometry samples, {vname} sent {sent}: none from the other pair")
        # A foreign stream interleaved with the partner's would be refused for its stamps or
        # frames; no_pose (a scan finding no pose in time) depends on the load, not on who sent.
        foreign = {k: n for k, n in planner.get("rejected", {"?": -1}).items() if k != "no_pose" and n != 0}
        check(not foreign, f"{pname} rejected no sample for its content (no interleaved foreign stream), "
                           f"got {planner.get('rejected')}")
        flown, written = vehicle.get("setpoints_received", -1), planner.get("setpoints_written", 0)
        check(0 < flown <= written, f"{vname} flew {flown} setpoints, {pname} wrote {written}: none from the other pair")
        check(vehicle.get("setpoints_rejected", -1) == 0, f"{vname} rejected no setpoint")
        check(vehicle.get("collisions", -1) == 0, f"{vname}: 0 collisions, got {vehicle.get('collisions')}")


def case_bad_files(c):
    k = c.keys("keys")
    o = c.keys("other")
    rc, err = c.run(["keys", "init", k])
    check(rc == 2 and k in err, f"keys init over an existing keystore: exit 2 naming it, got {rc}: {err.strip()}")
    rc, err = c.run(["keys", "add", k, "monitor", "--allow-subscribe", "rt/x"])
    check(rc == 2 and "monitor" in err, f"keys add of an existing identity: exit 2, got {rc}: {err.strip()}")

    def damaged(name, identity, damage):
        d = c.path(name)
        shutil.copytree(k, d)
        damage(os.path.join(d, "enclaves", identity))
        return d

    def garbage(path):
        with open(path, "w") as f:
            f.write("not a certificate\n")

    def tamper(path):
        with open(path) as f:
            t = f.read()
        with open(path, "w") as f:
            f.write(t.replace("<default>DENY</default>", "<default>ALLOW</default>"))

    cases = [
        ("missing key", "monitor", "key.pem", lambda e: os.remove(os.path.join(e, "key.pem"))),
        ("garbage certificate", "planner", "cert.pem", lambda e: garbage(os.path.join(e, "cert.pem"))),
        ("certificate of another CA", "vehicle", "cert.pem",
         lambda e: shutil.copy(os.path.join(o, "enclaves", "vehicle", "cert.pem"), os.path.join(e, "cert.pem"))),
        ("permissions edited after signing", "monitor", "permissions.p7s",
         lambda e: tamper(os.path.join(e, "permissions.p7s"))),
        ("governance of another CA", "planner", "governance.p7s",
         lambda e: shutil.copy(os.path.join(o, "enclaves", "governance.p7s"), os.path.join(e, "governance.p7s"))),
    ]
    for what, identity, file, damage in cases:
        d = damaged(what.replace(" ", "_"), identity, damage)
        named = os.path.join("enclaves", identity, file)
        commands = {"monitor": ["monitor", "--duration", "1", "--security", d],
                    "planner": ["run", "--source", "dds", "--security", d],
                    "vehicle": ["vehicle", "--max-time", "2", "--security", d]}
        for argv in (commands[identity], ["soak", "--duration", "10", "--out", c.path("soak-" + identity),
                                          "--security", d, "--identity", identity]):
            if argv[0] == "soak" and identity == "vehicle":
                continue  # soak runs a planner and monitors
            rc, err = c.run(argv)
            check(rc == 2 and named in err,
                  f"{what}: adit {argv[0]} exit 2 naming {named}, got {rc}: {err.strip()[:200]}")
    rc, err = c.run(["run", "--source", "dds", "--px4", "--security", k])
    check(rc == 2 and "uXRCE-DDS" in err and "loopback" in err,
          f"--security --px4: exit 2 explaining the agent, got {rc}: {err.strip()[:120]}")
    rc, err = c.run(["vehicle", "--px4", "--security", k])
    check(rc == 2 and "uXRCE-DDS" in err, f"adit vehicle --security --px4: exit 2, got {rc}")
    env_before = c.env.get("ADIT_SECURITY")
    c.env["ADIT_SECURITY"] = c.path("no_such_keystore")
    rc, err = c.run(["monitor", "--duration", "1"])
    check(rc == 2 and "no_such_keystore" in err, f"ADIT_SECURITY naming a missing keystore: exit 2, got {rc}")
    if env_before is None:
        c.env.pop("ADIT_SECURITY")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--adit", required=True)
    ap.add_argument("--case", required=True, choices=["telemetry", "other-ca", "fake-vehicle", "bad-files"])
    ap.add_argument("--domain", type=int, default=171)
    ap.add_argument("--keep", action="store_true", help="keep the work directory")
    args = ap.parse_args()
    if not os.access(args.adit, os.X_OK):
        print(f"security_cases.py: --adit {args.adit}: not an executable", file=sys.stderr)
        return 2
    work = tempfile.mkdtemp(prefix="adit-security-")
    try:
        c = Ctx(args.adit, work, args.domain)
        {"telemetry": case_telemetry, "other-ca": case_other_ca, "fake-vehicle": case_fake_vehicle,
         "bad-files": case_bad_files}[args.case](c)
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
