#!/usr/bin/python3
"""Checkpoint and restart of the six-stage SG-in-tube run (prm/sg_in_tube.prm).

  restart_test.py reference EVAR SRC WORK NP
      the uninterrupted run on NP ranks with a checkpoint after every step
      (all kept) in WORK/ref_NP
  restart_test.py spots EVAR SRC WORK NP REF TOL
      on NP ranks, for each stage type: continue from the checkpoint of
      WORK/ref_REF after the stage's first step, send SIGTERM to one rank
      (the last) as soon as the next step starts, check exit code 3 and the
      message, and compare results.csv and history.csv (every row so far)
      with the reference's to TOL. In deployment the run is killed with
      SIGKILL in its second step instead and continued from the newest
      checkpoint of its own directory (written on NP ranks) to the end:
      results.csv, history.csv and the final fields (u, reference shift,
      mean F_p per cell) against the reference to TOL. NP != REF: the same
      also from a restart on NP ranks that runs uninterrupted to the end,
      which the killed one must match to 1e-10 (same ranks).
  restart_test.py grow EVAR SRC WORK NP REF TOL STAGE
      on NP ranks (more than REF), continue from the checkpoint of
      WORK/ref_REF after the first step of STAGE uninterrupted to the end:
      results.csv, history.csv and the final fields against the reference
      to TOL (each rank reads every writer's file and keeps what it owns).
"""
import csv
import glob
import os
import re
import signal
import subprocess
import sys
import time

STAGES = ["prestress", "predeformation", "placement", "pressure switch", "deployment", "continuation"]
TIMEOUT = 600


def case(evar_src, out, keep=2):
    text = open(os.path.join(evar_src, "prm", "sg_in_tube.prm")).read()
    text = re.sub(r"(?m)^set Output directory.*$", "set Output directory = " + out, text)
    text = re.sub(r"(?m)^set Step observers.*$", "set Step observers = history, results, solution, test nodal dump",
                  text)
    text += "\nsubsection Checkpoint\n  set Directory = %s/checkpoints\n  set Every steps = 1\n  set Keep = %d\nend\n" % (
        out, keep)
    return text


def command(evar, np, prm, restart=None):
    cmd = ([evar] if np == 1 else ["mpirun", "-np", str(np), "--oversubscribe", evar]) + [prm]
    if restart:
        cmd += ["--restart", restart]
    return cmd


def rank_pids(proc, np):
    """The evar processes of a run: the process itself (1 rank) or mpirun's children."""
    if np == 1:
        return [proc.pid]
    out = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout.split()
    return [int(p) for p in out]


def segment(evar, np, prm, restart, stop_stage, how, log):
    """Runs until the first step of stop_stage (None: the first step; SIGKILL: the second) has started, then signals."""
    print("segment on %d rank(s): restart %s, stop in '%s' by %s" % (np, restart, stop_stage, how), flush=True)
    proc = subprocess.Popen(command(evar, np, prm, restart), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, bufsize=1)
    in_stage, steps, sent, lines = False, 0, False, []
    start = time.time()
    for line in proc.stdout:
        lines.append(line)
        log.write(line)
        if stop_stage is None or line.startswith("Stage '%s'" % stop_stage):
            in_stage = True
        if in_stage and line.startswith("  step ") and not sent:
            steps += 1
            if steps == (2 if how == "SIGKILL" else 1):
                pids = rank_pids(proc, np)
                if how == "SIGKILL":
                    for p in pids + ([proc.pid] if np > 1 else []):
                        os.kill(p, signal.SIGKILL)
                else:
                    os.kill(pids[-1], signal.SIGTERM)  # one rank only: every rank must stop with it
                sent = True
        if time.time() - start > TIMEOUT:
            proc.kill()
            raise SystemExit("FAIL: segment timed out")
    rc = proc.wait()
    text = "".join(lines)
    if not sent:
        raise SystemExit("FAIL: stage '%s' never started a step (exit %d)" % (stop_stage, rc))
    if how == "SIGKILL":
        if rc >= 0 and rc < 128 and rc != 137:
            # mpirun reports a killed rank as a non-zero exit; a run that ended normally is wrong here
            if rc == 0:
                raise SystemExit("FAIL: the killed run exited 0")
        return None
    if rc != 3:
        print(text[-3000:])
        raise SystemExit("FAIL: SIGTERM: exit code %d, expected 3" % rc)
    m = re.findall(r"SIGTERM received: stopped after the converged step at .*--restart (\S+) \(exit code 3\)", text)
    if len(m) != 1:
        print(text[-3000:])
        raise SystemExit("FAIL: SIGTERM: expected the stop message once, found it %d times" % len(m))
    print("  stopped: " + re.search(r"evar: SIGTERM received.*", text).group(0), flush=True)
    return m[0]


# Not compared: wall time, and what depends on round-off at the convergence
# test, in which two uninterrupted runs of this case on 2 ranks already differ
# (the converged residual, ~1e-12 N, and hence now and then one Newton
# iteration more or less).
NOISE = ("wall_time", "residual", "newton_iterations", "linear_iterations")


def read_csv(path, skip=NOISE):
    with open(path) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    keep = [i for i, h in enumerate(header) if h not in skip]
    return [header[i] for i in keep], [[r[i] for i in keep] for r in rows[1:]]


def read_timing_walls(path):
    """The wall column of timing.csv, one value per row."""
    rows = list(csv.DictReader(open(path)))
    return [float(r["wall"]) for r in rows]


def compare_tables(name, a, b, tol):
    ha, ra = a
    hb, rb = b
    if ha != hb:
        return "%s: other columns" % name, 0.
    if len(ra) != len(rb):
        return "%s: %d rows, reference %d" % (name, len(ra), len(rb)), 0.
    worst = 0.
    for c, h in enumerate(ha):
        try:
            x = [float(r[c]) for r in ra]
            y = [float(r[c]) for r in rb]
        except ValueError:
            if [r[c] for r in ra] != [r[c] for r in rb]:
                return "%s: column %s differs" % (name, h), 0.
            continue
        scale = max([abs(v) for v in y] + [1e-300])
        d = max(abs(p - q) for p, q in zip(x, y)) / scale
        worst = max(worst, d)
        if d > tol:
            return "%s: column %s differs by %.3g (relative to its largest value)" % (name, h, d), d
    return None, worst


def read_dump(out, kind):
    rows = []
    for f in sorted(glob.glob(os.path.join(out, kind + "_final_*.csv"))):
        with open(f) as fh:
            r = list(csv.reader(fh))
            rows += [[float(v) for v in row] for row in r[1:]]
    rows.sort(key=lambda r: (r[0], round(r[1], 6), round(r[2], 6), round(r[3], 6)))
    return rows


def compare_fields(out, ref, tol):
    worst = 0.
    for kind in ("nodal", "cells"):
        a, b = read_dump(out, kind), read_dump(ref, kind)
        if len(a) != len(b) or not a:
            return "%s: %d entries, reference %d" % (kind, len(a), len(b)), 0.
        for c in range(4, len(b[0])):
            scale = max(max(abs(r[c]) for r in b), 1e-300)
            if kind == "nodal":  # u and shift: relative to the largest component of either vector
                cols = range(4, 7) if c < 7 else range(7, 10)
                scale = max(max(abs(r[k]) for r in b for k in cols), 1e-300)
            d = max(abs(p[c] - q[c]) for p, q in zip(a, b)) / scale
            worst = max(worst, d)
            if d > tol:
                return "%s column %d differs by %.3g" % (kind, c, d), d
    return None, worst


def main():
    mode, evar, src, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    if mode == "reference":
        np = int(sys.argv[5])
        out = os.path.join(work, "ref_%d" % np)
        subprocess.run(["rm", "-rf", out])
        prm = os.path.join(work, "ref_%d.prm" % np)
        open(prm, "w").write(case(src, out, keep=1000))
        t = time.time()
        with open(os.path.join(work, "ref_%d.log" % np), "w") as log:
            rc = subprocess.run(command(evar, np, prm), stdout=log, stderr=subprocess.STDOUT, timeout=TIMEOUT).returncode
        print("reference on %d rank(s): exit %d, %.0f s" % (np, rc, time.time() - t))
        if rc != 0:
            print(open(os.path.join(work, "ref_%d.log" % np)).read()[-3000:])
            raise SystemExit("FAIL: the reference run failed")
        for line in open(os.path.join(work, "ref_%d.log" % np)):
            if line.startswith("  checkpoint "):
                last = line.strip()
        print("last " + last)
        return
    np = int(sys.argv[5])
    ref = os.path.join(work, "ref_" + sys.argv[6])
    tol = float(sys.argv[7])
    label = "%s_%d_from_%s" % (mode, np, sys.argv[6])
    out = os.path.join(work, label)
    subprocess.run(["rm", "-rf", out])
    prm = os.path.join(work, label + ".prm")
    open(prm, "w").write(case(src, out))
    # The reference's checkpoints by position.
    where = {}
    for d in sorted(glob.glob(os.path.join(ref, "checkpoints", "checkpoint_*"))):
        for line in open(os.path.join(d, "meta.txt")):
            if line.startswith("position = "):
                where[line[len("position = "):].split(", t =")[0]] = d
    failures = []

    def check(what, out_dir, ref_dir, tolerance, fields=False):
        for name in ("results.csv", "history.csv"):
            a, b = read_csv(os.path.join(out_dir, name)), read_csv(os.path.join(ref_dir, name))
            b = (b[0], b[1][:len(a[1])])  # the rows so far
            err, worst = compare_tables(name, a, b, tolerance)
            print("  %s %s %s: %d rows, largest difference %.3g (tolerance %g)%s" % (
                "FAIL" if err else "ok  ", what, name, len(a[1]), worst, tolerance, ": " + err if err else ""))
            if err:
                failures.append(what + ": " + err)
        if fields:
            err, worst = compare_fields(out_dir, ref_dir, tolerance)
            print("  %s %s final fields: largest difference %.3g (tolerance %g)%s" % (
                "FAIL" if err else "ok  ", what, worst, tolerance, ": " + err if err else ""))
            if err:
                failures.append(what + ": fields: " + err)

    t = time.time()
    if mode == "grow":
        key = "stage '%s' after step 1" % sys.argv[8]
        if key not in where:
            raise SystemExit("FAIL: the reference has no checkpoint '%s'" % key)
        print("on %d rank(s): restart %s (written on %s), uninterrupted to the end" % (np, where[key], sys.argv[6]),
              flush=True)
        with open(os.path.join(work, label + ".log"), "w") as log:
            rc = subprocess.run(command(evar, np, prm, where[key]), stdout=log, stderr=subprocess.STDOUT,
                                timeout=TIMEOUT).returncode
        if rc != 0:
            print(open(os.path.join(work, label + ".log")).read()[-3000:])
            raise SystemExit("FAIL: the restart on %d ranks failed (exit %d)" % (np, rc))
        elapsed = time.time() - t
        check("written on %s rank(s), restarted on %d" % (sys.argv[6], np), out, ref, tol, fields=True)
        # timing.csv: the rows this process wrote (after the checkpoint's
        # copy) cover the time since its set-up. The run's clock (history.csv
        # wall_time) continues from the checkpoint's W_ck, so they sum to the
        # clock's advance W_end - W_ck plus the reading of the checkpoint,
        # not W_ck more (the original run counted again in the first row).
        ck_out = os.path.join(where[key], "output")
        ours = read_timing_walls(os.path.join(out, "timing.csv"))[
            len(read_timing_walls(os.path.join(ck_out, "timing.csv"))):]
        w_ck = float(list(csv.DictReader(open(os.path.join(ck_out, "history.csv"))))[-1]["wall_time"])
        w_end = float(list(csv.DictReader(open(os.path.join(out, "history.csv"))))[-1]["wall_time"])
        excess = sum(ours) - (w_end - w_ck)
        ok = 0 < len(ours) and excess < 0.5 * w_ck
        print("  %s timing.csv: %d rows after the restart cover %.2f s, the clock advanced %.2f s (W_ck = %.2f s)" % (
            "ok  " if ok else "FAIL", len(ours), sum(ours), w_end - w_ck, w_ck))
        if not ok:
            failures.append("timing.csv rows after the restart cover %.2f s, %.2f s more than the clock advanced" % (
                sum(ours), excess))
        print("%.0f s" % elapsed)
        if failures:
            print("FAIL:\n  " + "\n  ".join(failures))
        sys.exit(1 if failures else 0)
    with open(os.path.join(work, label + ".log"), "w") as log:
        # Another mesh: refused, naming what differs.
        other = case(src, out + "_other").replace("set Circumferential elements = 16", "set Circumferential elements = 20")
        open(out + "_other.prm", "w").write(other)
        r = subprocess.run(command(evar, np, out + "_other.prm", where["stage 'prestress' after step 1"]),
                           capture_output=True, text=True, timeout=TIMEOUT)
        text = r.stdout + r.stderr
        refused = r.returncode == 1 and "was written for another case; what differs" in text and \
            "cells: checkpoint '400', this case '456'" in text
        print("  %s another mesh refused (exit %d)" % ("ok  " if refused else "FAIL", r.returncode))
        if not refused:
            print(text[-2000:])
            failures.append("a checkpoint of another mesh was not refused with the differences")
        # A stage the checkpoint has not started may be given other steps (it
        # runs; stopped by SIGTERM after its first step, exit 3); a stage it
        # has started may not (refused, naming the stage).
        def with_steps(text, stage, n):
            return re.sub(r"(subsection Stage %s\n(?:.*\n)*?\s*set Number of steps\s*=\s*)\d+" % stage,
                          r"\g<1>%d" % n, text, count=1)
        later = with_steps(case(src, out + "_later"), "continuation", 3)
        assert later != case(src, out + "_later")
        open(out + "_later.prm", "w").write(later)
        segment(evar, np, out + "_later.prm", where["stage 'prestress' after step 1"], None, "SIGTERM", log)
        print("  ok   a stage not yet started (continuation) with 3 instead of 2 steps: accepted", flush=True)
        started = with_steps(case(src, out + "_started"), "prestress", 2)
        open(out + "_started.prm", "w").write(started)
        r = subprocess.run(command(evar, np, out + "_started.prm", where["stage 'predeformation' after step 1"]),
                           capture_output=True, text=True, timeout=TIMEOUT)
        text = r.stdout + r.stderr
        refused = r.returncode == 1 and \
            "stage prestress: checkpoint 'end time 1, 1 steps', this case 'end time 1, 2 steps'" in text
        print("  %s a started stage (prestress) with 2 instead of 1 steps refused (exit %d)" % (
            "ok  " if refused else "FAIL", r.returncode))
        if not refused:
            print(text[-2000:])
            failures.append("a checkpoint whose started stage has other steps was not refused naming the stage")
        for stage in STAGES:
            key = "stage '%s' after step 1" % stage
            if key not in where:
                raise SystemExit("FAIL: the reference has no checkpoint '%s'" % key)
            if stage != "deployment":
                segment(evar, np, prm, where[key], None, "SIGTERM", log)
                check("restart in " + stage, out, ref, tol)
                continue
            segment(evar, np, prm, where[key], None, "SIGKILL", log)
            newest = os.path.join(out, "checkpoints")
            print("  killed; continue from the newest checkpoint in " + newest, flush=True)
            rc = subprocess.run(command(evar, np, prm, newest), stdout=log, stderr=subprocess.STDOUT,
                                timeout=TIMEOUT).returncode
            if rc != 0:
                raise SystemExit("FAIL: the run after SIGKILL failed (exit %d)" % rc)
            if np == int(sys.argv[6]):
                check("SIGKILL in deployment, to the end", out, ref, tol, fields=True)
            else:
                # The same restart on NP ranks uninterrupted: the killed one must match it to 1e-10.
                whole = out + "_uninterrupted"
                subprocess.run(["rm", "-rf", whole])
                prm_whole = whole + ".prm"
                open(prm_whole, "w").write(case(src, whole))
                print("segment on %d rank(s): restart %s, uninterrupted to the end" % (np, where[key]), flush=True)
                rc = subprocess.run(command(evar, np, prm_whole, where[key]), stdout=log, stderr=subprocess.STDOUT,
                                    timeout=TIMEOUT).returncode
                if rc != 0:
                    raise SystemExit("FAIL: the uninterrupted restart failed (exit %d)" % rc)
                check("SIGKILL in deployment against the same restart uninterrupted", out, whole, 1e-10, fields=True)
                check("written on %s ranks, restarted on %d" % (sys.argv[6], np), whole, ref, tol, fields=True)
    print("%.0f s" % (time.time() - t))
    if failures:
        print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
