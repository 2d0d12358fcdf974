"""Shared by tests/hostile_input/bad_input_table.py and fuzz_input.py: the
valid base cases of this directory, a small editor of .prm text, and one run
of evar classified as ok / rejected (exit 1 with a message) / crash / hang.
tube.msh is tests/data/tube.geo with nl = 3 (3 layers along the axis),
meshed by 'gmsh -3 -format msh2' (192 hexes: physical volumes 1 wall,
2 ILT; surfaces 11 lumen, 12 abluminal, 13 inlet, 14 outlet)."""
import os
import re
import shutil
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
BASE_FILES = ["cyl.prm", "msh.prm", "vessel.prm", "aaa.prm", "tube.msh", "centreline.csv", "hounsfield.csv"]
# What only an abnormal end prints (an uncaught exception, a signal, an MPI abort).
ABNORMAL = re.compile(r"terminate called|Segmentation fault|MPI_ABORT|Aborted|core dumped|"
                      r"An error occurred in line")


def read_base(name):
    with open(os.path.join(HERE, name)) as f:
        return f.read()


def copy_base_files(work):
    os.makedirs(work, exist_ok=True)
    for f in BASE_FILES:
        shutil.copy(os.path.join(HERE, f), os.path.join(work, f))


def set_entry(text, path, value):
    """Set the entry 'Sub/Sub/Entry' of a .prm text to value (a string), or
    with value None delete it; adds the entry (and subsections) if missing."""
    parts = path.split("/")
    subs, entry = parts[:-1], parts[-1]
    lines = text.split("\n")
    stack = []
    pattern = re.compile(r"^(\s*)set\s+" + re.escape(entry) + r"\s*=.*$")
    end_of_target = None
    for i, line in enumerate(lines):
        s = line.strip()
        if s.startswith("subsection "):
            stack.append(s[len("subsection "):].strip())
        elif s == "end":
            if stack == subs and end_of_target is None:
                end_of_target = i
            if stack:
                stack.pop()
        elif stack == subs and pattern.match(line):
            if value is None:
                del lines[i]
            else:
                lines[i] = pattern.match(line).group(1) + "set " + entry + " = " + value
            return "\n".join(lines)
    if value is None:
        return text
    if subs and end_of_target is not None:
        lines.insert(end_of_target, "  " * len(subs) + "set " + entry + " = " + value)
        return "\n".join(lines)
    block = ["subsection " + s for s in subs] + ["set " + entry + " = " + value] + ["end"] * len(subs)
    return text.rstrip("\n") + "\n" + "\n".join(block) + "\n"


def run_evar(evar, args, cwd, timeout):
    """(status, exit code, output, seconds): status is 'ok' (exit 0),
    'rejected' (exit 1, no sign of an abnormal end), 'hang' (timeout),
    'crash' (a signal, an exit code other than 0 and 1, or an abnormal end)."""
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               EVAR_ERROR_WAIT_SECONDS="5")
    start = time.time()
    try:
        p = subprocess.run([evar] + args, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=timeout)
    except subprocess.TimeoutExpired as e:
        out = (e.stdout or b"").decode(errors="replace")
        return "hang", None, out, time.time() - start
    out = p.stdout.decode(errors="replace")
    seconds = time.time() - start
    if p.returncode == 0:
        status = "ok"
    elif p.returncode == 1 and not ABNORMAL.search(out):
        status = "rejected"
    else:
        status = "crash"
    return status, p.returncode, out, seconds
