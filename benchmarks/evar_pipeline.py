#!/usr/bin/env python3
"""Where the time of an EVAR run goes, per stage.

Runs a case (a prm file) with MPI and writes one CSV row per stage from the
timing.csv that evar writes for every converged step (and one row 'total'):

  benchmarks/evar_pipeline.py [options] case.prm stages.csv
  benchmarks/evar_pipeline.py --from OUTPUT_DIR stages.csv   (no run)

options: --np N (MPI ranks, default 2), --build DIR (default build/),
         --work DIR (where the run's output goes, default a temporary folder
         beside stages.csv), --set "Entry = value" (appended to the case;
         repeatable; subsections as "subsection/Entry = value").

Columns: stage, steps, cutbacks, newton_iterations, newton_per_step,
linear_iterations, linear_per_newton, max_linear_per_newton, wall_s and its
split (each the largest over the ranks, s): assembly_s (of it cells_s, the
element kernels and loads of all bodies, coupling_<name>_prepare_s, the
contact search and the exchange of surfaces, and coupling_<name>_s, the
evaluation of tying and contact), pattern_s, linear_setup_s (AMG hierarchy or
factorisation), linear_solve_s, output_s, other_s; counts: pattern_rebuilds
(sparsity pattern), direct_analyses, direct_factorisations and
direct_reused_factors (MUMPS solves that reused old factors as GMRES'
preconditioner; 0 where timing.csv predates these columns); peak memory per rank
(VmHWM, MB: the largest rank) and summed over the ranks; work_balance: the
largest rank's cells and coupling evaluation over the ranks' mean (1:
balanced). Benchmarks measure:
nothing here asserts a time. The machine goes to stages_machine.txt.
"""
import csv
import os
import platform
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
# Count columns of timing.csv (not seconds), summed per stage.
COUNTS = ("pattern_rebuilds", "direct_analyses", "direct_factorisations", "direct_reused_factors")
ROOT = os.path.dirname(HERE)


def case_with(prm_text, sets, output_dir):
    """The case text with the output directory (and --set entries) replaced:
    top-level entries as 'set X = v', 'A/B/X = v' in nested subsections."""
    lines = [prm_text, "", "set Output directory = " + output_dir]
    for s in sets:
        path, value = s.split("=", 1)
        parts = [p.strip() for p in path.strip().split("/")]
        for p in parts[:-1]:
            lines.append("subsection " + p)
        lines.append("set %s = %s" % (parts[-1], value.strip()))
        for _ in parts[:-1]:
            lines.append("end")
    return "\n".join(lines) + "\n"


def inline_includes(path):
    """The prm file with 'include' lines replaced by the file they name
    (relative to the including file), so the case can be copied elsewhere."""
    out = []
    for line in open(path):
        s = line.strip()
        if s.startswith("include "):
            name = s[len("include "):].strip()
            if not os.path.isabs(name):
                name = os.path.join(os.path.dirname(os.path.abspath(path)), name)
            out.append(inline_includes(name))
        else:
            out.append(line.rstrip("\n"))
    return "\n".join(out)


def run_case(prm, np, build, work, sets):
    os.makedirs(work, exist_ok=True)
    out = os.path.join(work, "output")
    shutil.rmtree(out, ignore_errors=True)
    case = os.path.join(work, "case.prm")
    with open(case, "w") as f:
        f.write(case_with(inline_includes(prm), sets, out))
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    command = ["mpirun", "-np", str(np), "--oversubscribe", os.path.join(build, "bin", "evar"), case]
    start = time.time()
    with open(os.path.join(work, "evar.log"), "w") as log:
        # From the caller's directory, like scripts/run.sh (input files named
        # relative to it).
        rc = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT, env=env).returncode
    elapsed = time.time() - start
    if rc != 0:
        sys.stdout.write(open(os.path.join(work, "evar.log")).read()[-4000:])
        raise SystemExit("evar_pipeline: the run failed (exit code %d); log in %s" % (rc, work))
    return out, elapsed


def stage_rows(timing_csv):
    """Per stage, in order: the sums of its steps' rows."""
    rows = list(csv.DictReader(open(timing_csv)))
    if not rows:
        raise SystemExit("evar_pipeline: %s has no rows" % timing_csv)
    couplings = [c for c in rows[0] if c.startswith("coupling_")]
    cells = [c for c in rows[0] if c.startswith("cells_")]
    stages, order = {}, []
    for r in rows:
        # 'prestress hold', 'deployment relaxation': rows of their stage.
        name = r["stage"]
        for suffix in (" hold", " relaxation", " equilibrium"):
            if name.endswith(suffix):
                name = name[: -len(suffix)]
        if name not in stages:
            order.append(name)
            stages[name] = dict(steps=0, cutbacks=0, newton=0, linear=0, max_linear=0,
                                wall=0., assembly=0., cells=0., pattern=0., setup=0., solve=0.,
                                output=0., other=0., peak=0., peak_sum=0., work=0., mean=0.,
                                couplings={c: 0. for c in couplings})
            stages[name].update({k: 0 for k in COUNTS})
        s = stages[name]
        for k in COUNTS:
            if r.get(k):
                s[k] += int(round(float(r[k])))
        f = lambda k: float(r[k])
        if name != "setup":
            s["steps"] += 1
        s["cutbacks"] += int(r["cutbacks"])
        s["newton"] += int(r["newton_iterations"])
        s["linear"] += int(r["linear_iterations"])
        s["max_linear"] = max(s["max_linear"], int(r["max_linear_iterations"]))
        for key, col in (("wall", "wall"), ("assembly", "assembly"), ("pattern", "pattern"),
                         ("setup", "linear_setup"), ("solve", "linear_solve"), ("output", "output"),
                         ("other", "other")):
            s[key] += f(col)
        s["cells"] += sum(f(c) for c in cells)
        if "work_max" in r:
            s["work"] += f("work_max")
            s["mean"] += f("work_mean")
        for c in couplings:
            s["couplings"][c] += f(c)
        s["peak"] = max(s["peak"], f("peak_memory_max_mb"))
        s["peak_sum"] = max(s["peak_sum"], f("peak_memory_sum_mb"))
    return order, stages, couplings


def write_stages(order, stages, couplings, path):
    total = dict(steps=0, cutbacks=0, newton=0, linear=0, max_linear=0, wall=0., assembly=0., cells=0.,
                 pattern=0., setup=0., solve=0., output=0., other=0., peak=0., peak_sum=0., work=0., mean=0.,
                 couplings={c: 0. for c in couplings})
    total.update({k: 0 for k in COUNTS})
    for name in order:
        s = stages[name]
        for k in total:
            if k == "couplings":
                for c in couplings:
                    total[k][c] += s[k][c]
            elif k in ("max_linear", "peak", "peak_sum"):
                total[k] = max(total[k], s[k])
            else:
                total[k] += s[k]
    header = ["stage", "steps", "cutbacks", "newton_iterations", "newton_per_step", "linear_iterations",
              "linear_per_newton", "max_linear_per_newton", "wall_s", "assembly_s", "work_balance",
              "cells_s"] + \
             [c + "_s" for c in couplings] + \
             ["pattern_s", "linear_setup_s", "linear_solve_s", "output_s", "other_s"] + list(COUNTS) + \
             ["peak_memory_rank_mb", "peak_memory_sum_mb"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for name, s in [(n, stages[n]) for n in order] + [("total", total)]:
            w.writerow([name, s["steps"], s["cutbacks"], s["newton"],
                        "%.2f" % (s["newton"] / s["steps"]) if s["steps"] else "",
                        s["linear"], "%.1f" % (s["linear"] / s["newton"]) if s["newton"] else "",
                        s["max_linear"]] +
                       ["%.2f" % s[k] for k in ("wall", "assembly")] +
                       ["%.2f" % (s["work"] / s["mean"]) if s["mean"] > 0 else "", "%.2f" % s["cells"]] +
                       ["%.2f" % s["couplings"][c] for c in couplings] +
                       ["%.2f" % s[k] for k in ("pattern", "setup", "solve", "output", "other")] +
                       [s[k] for k in COUNTS] +
                       ["%.0f" % s["peak"], "%.0f" % s["peak_sum"]])
    return total


def machine(np):
    model = ""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = ""
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = "%.1f GiB" % (int(line.split()[1]) / 2 ** 20)
    except OSError:
        pass
    return "%s; %d cores; %s; %s; %d MPI ranks" % (model, os.cpu_count() or 0, mem, platform.platform(), np)


def main(argv):
    np, build, work, sets, source = 2, os.path.join(ROOT, "build"), None, [], None
    args = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("--np", "--build", "--work", "--set", "--from"):
            if i + 1 >= len(argv):
                raise SystemExit(__doc__)
            v = argv[i + 1]
            if a == "--np":
                np = int(v)
            elif a == "--build":
                build = os.path.abspath(v)
            elif a == "--work":
                work = os.path.abspath(v)
            elif a == "--set":
                sets.append(v)
            else:
                source = os.path.abspath(v)
            i += 2
        elif a in ("-h", "--help"):
            print(__doc__)
            return
        else:
            args.append(a)
            i += 1
    if (source is None and len(args) != 2) or (source is not None and len(args) != 1):
        raise SystemExit(__doc__)
    out_csv = os.path.abspath(args[-1])
    elapsed = None
    if source is None:
        if work is None:
            work = os.path.splitext(out_csv)[0] + "_run"
        source, elapsed = run_case(os.path.abspath(args[0]), np, build, work, sets)
    order, stages, couplings = stage_rows(os.path.join(source, "timing.csv"))
    total = write_stages(order, stages, couplings, out_csv)
    text = machine(np) + "\n"
    if elapsed is not None:
        text += "mpirun wall time %.1f s (evar's own: %.1f s)\n" % (elapsed, total["wall"])
    with open(os.path.splitext(out_csv)[0] + "_machine.txt", "w") as f:
        f.write(text)
    sys.stdout.write(text)
    sys.stdout.write(open(out_csv).read())


if __name__ == "__main__":
    main(sys.argv[1:])
