#!/usr/bin/python3
"""Seeded fuzz test of evar's input checks (issue 15, item 6): mutations of
the valid base cases of this directory (.prm text, the Gmsh mesh tube.msh,
the centreline and Hounsfield CSVs), each checked by 'evar --check' (parse,
build the mesh and the system, no solve), many files per process.
Asserts for every case:
  - no crash (signal, abort, uncaught exception) and no hang (no answer
    within PER_CASE_TIMEOUT s);
  - a benign mutation (comments, blank lines, spacing, a header, a valid
    value changed within its range, noise far below the element size) is
    accepted;
  - a rejected case has a message that names where the problem is: the
    mutated mesh or CSV file; for a .prm, the .prm itself, the entry, its
    subsection or the new value of a changed line, or (after a deleted,
    swapped, truncated or damaged line, which changes what the other entries
    mean) any entry or subsection of the file; and no library's internal
    error text (stack trace, 'An error occurred in line');
and that some mutations of each kind are rejected (the fuzzer does
something). A few rejected cases are rerun alone: exit code 1, the same
message. Deterministic: the cases depend on --seed only.
  fuzz_input.py EVAR [--seed N] [--cases N] [--keep DIR]"""
import os
import random
import re
import select
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from evar_inputs import ABNORMAL, copy_base_files, read_base, run_evar, set_entry  # noqa: E402

PER_CASE_TIMEOUT = 30
BAD_TOKENS = ["nan", "inf", "-inf", "1e999", "-1e999", "-1", "0", "", "abc", "1,2,3", "99999999999999999999",
              "-0", "1e-300", "#", "$", "\u00e9\u00e8", "x" * 300, "1e308", "0x1p3", "2.5.1", ";", ":", "1e5",
              "100000000", "-100000000", "true", "t*t*1e300", "1/0", "sqrt(-1)"]


class Case:
    def __init__(self, index, kind, benign, prm_text, files, names):
        self.index, self.kind, self.benign = index, kind, benign
        self.prm = "case_%04d.prm" % index
        self.prm_text, self.files, self.names = prm_text, files, names


def set_lines(text):
    return [i for i, l in enumerate(text.split("\n")) if l.strip().startswith("set ")]


def line_names(line):
    """Names a message may use for the mutated .prm line: the entry name, the
    subsection heading, the values on it."""
    s = line.strip()
    m = re.match(r"set\s+(.+?)\s*=\s*(.*)$", s)
    if m:
        return [m.group(1)] + [v.strip() for v in re.split(r"[,:]", m.group(2)) if len(v.strip()) > 2]
    m = re.match(r"subsection\s+(.+)$", s)
    if m:
        return [m.group(1).split()[-1]]
    return []


def section_of(text, line_index):
    """The innermost subsection name around a line (for messages that name the subsection)."""
    stack = []
    for l in text.split("\n")[:line_index]:
        s = l.strip()
        if s.startswith("subsection "):
            stack.append(s[len("subsection "):])
        elif s == "end" and stack:
            stack.pop()
    return stack[-1].split()[-1] if stack else None


def prm_names(text):
    """Every entry and subsection name of a .prm text: what a message may
    name after a mutation that is not local to one line (a deleted, swapped
    or truncated line changes what the other entries mean)."""
    names = []
    for l in text.split("\n"):
        m = re.match(r"\s*(?:set\s+(.+?)\s*=|subsection\s+(.+))", l)
        if m:
            names.append((m.group(1) or m.group(2)).strip())
    return names


def mutate_prm(rng, base, text):
    """(kind, benign, text, names): names the message may use."""
    lines = text.split("\n")
    idx = set_lines(text)
    op = rng.choice(["token", "token", "token", "token", "delete", "swap", "drop_end", "truncate", "bytes",
                     "comment", "blank", "spacing", "steps", "scale"])
    if op == "comment":
        k = rng.randrange(len(lines) + 1)
        lines.insert(k, rng.choice(["# a comment", "   # indented comment", "#"]))
        return "prm comment", True, "\n".join(lines), []
    if op == "blank":
        k = rng.randrange(len(lines) + 1)
        lines[k:k] = [""] * rng.randint(1, 3)
        return "prm blank lines", True, "\n".join(lines), []
    if op == "spacing":
        k = rng.choice(idx)
        lines[k] = re.sub(r"\s*=\s*", rng.choice([" =  ", "=", "   =   "]), lines[k], count=1)
        lines[k] = rng.choice(["", "  ", "\t"]) + lines[k].strip() + rng.choice(["", "  ", " \t"])
        return "prm spacing", True, "\n".join(lines), []
    if op == "steps":
        stage = re.search(r"subsection Stage (\S+)", text).group(1)
        return "prm valid value", True, set_entry(text, "Stage " + stage + "/Number of steps",
                                                  str(rng.randint(1, 20))), []
    if op == "scale":
        # A value changed within its valid range.
        if base == "cyl":
            path, value = rng.choice([("Body tube/neo-Hooke/c", "%.4g" % rng.uniform(0.01, 1.)),
                                      ("Mesh/Outer radius", "%.4g" % rng.uniform(11., 20.)),
                                      ("Load lumen pressure/Value", "%.3g*t" % rng.uniform(0., 0.05))])
        elif base == "aaa":
            path, value = rng.choice([("Synthetic AAA/Axial element size", "%.3g" % rng.uniform(8., 12.)),
                                      ("Synthetic AAA/Random seed", str(rng.randint(0, 1000)))])
        else:
            path, value = ("Load lumen pressure/Value", "%.3g*t" % rng.uniform(0., 20.))
        return "prm valid value", True, set_entry(text, path, value), []
    if op == "token":
        k = rng.choice(idx)
        names = line_names(lines[k]) + [section_of(text, k) or "case_"]
        head = lines[k].split("=")[0]
        token = rng.choice(BAD_TOKENS)
        lines[k] = head + "= " + token
        return "prm bad value", False, "\n".join(lines), names + ([token] if len(token) > 2 else [])
    if op == "delete":
        k = rng.randrange(len(lines))
        names = line_names(lines[k]) + [section_of(text, k) or "case_"]
        del lines[k]
        return "prm line deleted", False, "\n".join(lines), names + prm_names(text)
    if op == "swap":
        a, b = rng.randrange(len(lines)), rng.randrange(len(lines))
        names = line_names(lines[a]) + line_names(lines[b]) + [section_of(text, a) or "case_",
                                                              section_of(text, b) or "case_"]
        lines[a], lines[b] = lines[b], lines[a]
        return "prm lines swapped", False, "\n".join(lines), names + prm_names(text)
    if op == "drop_end":
        ends = [i for i, l in enumerate(lines) if l.strip() == "end"]
        k = rng.choice(ends)
        del lines[k]
        return "prm unbalanced subsection", False, "\n".join(lines), prm_names(text)
    if op == "truncate":
        k = rng.randrange(len(text))
        return "prm truncated", False, text[:k], prm_names(text)
    k = rng.randrange(len(text))
    junk = "".join(chr(rng.choice([0, 1, 7, 27, 127, 0xe9, ord("{"), ord("="), ord("\n")])) for _ in range(4))
    return "prm random bytes", False, text[:k] + junk + text[k:], prm_names(text)


def number_tokens(lines, begin, end):
    out = []
    for k in range(begin, end):
        for m in re.finditer(r"\S+", lines[k]):
            out.append((k, m.start(), m.end()))
    return out


def mutate_msh(rng, text):
    lines = text.split("\n")
    op = rng.choice(["truncate", "delete", "token", "token", "token", "element_type", "node_ref", "swap",
                     "bytes", "drop_marker", "trailing"])
    if op == "trailing":
        return "msh trailing blank lines", True, text + "\n\n"
    if op == "truncate":
        return "msh truncated", False, text[:rng.randrange(len(text))]
    if op == "delete":
        del lines[rng.randrange(len(lines))]
        return "msh line deleted", False, "\n".join(lines)
    if op == "swap":
        a, b = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[a], lines[b] = lines[b], lines[a]
        return "msh lines swapped", False, "\n".join(lines)
    if op == "drop_marker":
        markers = [i for i, l in enumerate(lines) if l.startswith("$")]
        del lines[rng.choice(markers)]
        return "msh section marker deleted", False, "\n".join(lines)
    if op == "bytes":
        k = rng.randrange(len(text))
        return "msh random bytes", False, text[:k] + "\x00\x01%\xff" + text[k:]
    eb, ee = lines.index("$Elements") + 2, lines.index("$EndElements")
    nb, ne = lines.index("$Nodes") + 2, lines.index("$EndNodes")
    if op == "element_type":
        k = rng.randrange(eb, ee)
        f = lines[k].split()
        f[1] = str(rng.choice([1, 2, 4, 6, 7, 12, 99, -5]))
        lines[k] = " ".join(f)
        return "msh element type", False, "\n".join(lines)
    if op == "node_ref":
        k = rng.randrange(eb, ee)
        f = lines[k].split()
        j = rng.randrange(3 + int(f[2]), len(f))
        f[j] = str(rng.choice([0, -1, 100000, rng.randint(1, 320)]))
        lines[k] = " ".join(f)
        return "msh node reference", False, "\n".join(lines)
    k, a, b = rng.choice(number_tokens(lines, nb, ne) + number_tokens(lines, eb, ee))
    lines[k] = lines[k][:a] + rng.choice(["nan", "inf", "1e999", "-7", "abc", "3.5", "1e9", ""]) + lines[k][b:]
    return "msh number replaced", False, "\n".join(lines)


def mutate_csv(rng, which, text):
    lines = [l for l in text.split("\n") if l != ""]
    op = rng.choice(["delete", "duplicate", "field", "field", "add_column", "drop_column", "reverse", "noise",
                     "comment", "no_header", "spacing", "swap"])
    n_values = 1 if which == "hounsfield.csv" else 0
    if op == "comment":
        lines.insert(rng.randrange(len(lines) + 1), "# comment")
        return "csv comment", True, "\n".join(lines) + "\n"
    if op == "no_header":
        return "csv without header", True, "\n".join(lines[1:]) + "\n"
    if op == "spacing":
        return "csv spacing", True, "\n".join(re.sub(",", rng.choice([", ", " ,", " ; ", "\t"]), l)
                                               for l in lines) + "\n"
    if op == "noise":
        # 1e-3 mm on x and y: far below the 3 mm element size, the curve stays monotone.
        out = [lines[0]]
        for l in lines[1:]:
            f = l.split(",")
            for j in range(2):
                f[j] = "%.6f" % (float(f[j]) + rng.uniform(-1e-3, 1e-3))
            out.append(",".join(f))
        return "csv noise", True, "\n".join(out) + "\n"
    if op == "reverse":
        return "csv reversed", which == "hounsfield.csv", "\n".join([lines[0]] + lines[1:][::-1]) + "\n"
    if op == "delete":
        del lines[rng.randrange(1, len(lines))]
        return "csv line deleted", False, "\n".join(lines) + "\n"
    if op == "duplicate":
        k = rng.randrange(1, len(lines))
        lines.insert(k, lines[k])
        return "csv line duplicated", which == "hounsfield.csv", "\n".join(lines) + "\n"
    if op == "swap":
        a, b = rng.randrange(1, len(lines)), rng.randrange(1, len(lines))
        lines[a], lines[b] = lines[b], lines[a]
        return "csv lines swapped", which == "hounsfield.csv" or a == b, "\n".join(lines) + "\n"
    k = rng.randrange(1, len(lines))
    f = lines[k].split(",")
    if op == "field":
        f[rng.randrange(len(f))] = rng.choice(["nan", "inf", "", "abc", "1e999", "--1"])
    elif op == "add_column":
        f += ["1", "2"][:1 + (n_values == 1)]
    else:
        f = f[:-1 - n_values]
    lines[k] = ",".join(f)
    return "csv bad field", False, "\n".join(lines) + "\n"


def make_cases(seed, n):
    rng = random.Random(seed)
    cases = []
    for i in range(n):
        r = rng.random()
        if r < 0.55:
            base = rng.choice(["cyl", "cyl", "msh", "vessel", "aaa"])
            kind, benign, text, names = mutate_prm(rng, base, read_base(base + ".prm"))
            cases.append(Case(i, kind, benign, text, {}, names + ["case_%04d.prm" % i]))
        elif r < 0.8:
            base = rng.choice(["msh", "vessel"])
            kind, benign, content = mutate_msh(rng, read_base("tube.msh"))
            name = "m%04d_tube.msh" % i
            text = read_base(base + ".prm").replace("= tube.msh", "= " + name)
            cases.append(Case(i, kind, benign, text, {name: content}, [name]))
        else:
            which = rng.choice(["centreline.csv", "hounsfield.csv"])
            kind, benign, content = mutate_csv(rng, which, read_base(which))
            name = "c%04d_%s" % (i, which)
            text = read_base("vessel.prm").replace("= " + which, "= " + name)
            cases.append(Case(i, kind, benign, text, {name: content}, [name]))
    return cases


def write_cases(cases, work):
    copy_base_files(work)
    for c in cases:
        with open(os.path.join(work, c.prm), "w", encoding="utf-8", errors="surrogateescape") as f:
            f.write(c.prm_text)
        for name, content in c.files.items():
            with open(os.path.join(work, name), "w", encoding="utf-8", errors="surrogateescape") as f:
                f.write(content)


def check_batch(evar, cases, work):
    """Runs 'evar --check' on the cases without a result, restarting after a
    crash or a hang (the case being checked then gets that status); returns
    {index: (status, message)}."""
    results = {}
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    by_prm = {c.prm: c for c in cases}
    pending = list(cases)
    line_re = re.compile(r"evar --check: (case_\d{4}\.prm): (checking|ok|error:)(.*)$")
    while pending:
        p = subprocess.Popen([evar, "--check"] + [c.prm for c in pending], cwd=work, env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        current, status, text = None, None, []
        buffer, last, hung = b"", time.time(), False

        def close():
            if current is not None and status is not None:
                results[by_prm[current].index] = (status, "\n".join(text))

        while True:
            r, _, _ = select.select([p.stdout], [], [], 1.)
            if r:
                chunk = os.read(p.stdout.fileno(), 65536)
                if not chunk:
                    break
                buffer += chunk
                *complete, buffer = buffer.split(b"\n")
                for raw in complete:
                    line = raw.decode(errors="replace")
                    m = line_re.match(line)
                    if m and m.group(2) == "checking":
                        close()
                        current, status, text, last = m.group(1), None, [], time.time()
                    elif m and m.group(1) == current:
                        status = "ok" if m.group(2) == "ok" else "rejected"
                        text = [m.group(3).strip()] if status == "rejected" else []
                    elif current is not None:
                        text.append(line)
            elif current is not None and status is None and time.time() - last > PER_CASE_TIMEOUT:
                p.kill()
                hung = True
                break
        p.wait()
        if current is not None and status is None:
            status = "hang" if hung else "crash"
            text = ["exit %s after: %s" % (p.returncode, "\n".join(text)[-2000:])]
        close()
        if current is None:
            # Died before the first case: every pending case would do the same.
            for c in pending:
                results[c.index] = ("crash", "exit %s before any case" % p.returncode)
        pending = [c for c in pending if c.index not in results]
    return results


def names_location(case, message):
    return any(n and n in message for n in case.names)


def main():
    args = sys.argv[1:]
    evar = args[0]
    seed = int(args[args.index("--seed") + 1]) if "--seed" in args else 20261221
    n = int(args[args.index("--cases") + 1]) if "--cases" in args else 520
    keep = args[args.index("--keep") + 1] if "--keep" in args else None
    work = keep or tempfile.mkdtemp(prefix="fuzz_input_")
    os.makedirs(work, exist_ok=True)
    start = time.time()
    cases = make_cases(seed, n)
    write_cases(cases, work)
    results = check_batch(evar, cases, work)
    failures = []
    stats = {}
    for c in cases:
        status, message = results[c.index]
        st = stats.setdefault(c.kind, {"ok": 0, "rejected": 0, "bad": 0})
        st[status if status in ("ok", "rejected") else "bad"] += 1
        if status in ("crash", "hang"):
            failures.append((c, status + ": " + message))
        elif c.benign and status != "ok":
            failures.append((c, "a benign mutation was rejected: " + message))
        elif status == "rejected":
            if not message.strip():
                failures.append((c, "rejected without a message"))
            elif ABNORMAL.search(message) or "Stacktrace" in message:
                failures.append((c, "the message is a library's internal error: " + message))
            elif not names_location(c, message):
                failures.append((c, "the message names none of " + repr(c.names) + ": " + message))
    for kind, st in sorted(stats.items()):
        print("%-30s accepted %3d  rejected %3d  crash/hang %d" % (kind, st["ok"], st["rejected"], st["bad"]))
    n_rejected = sum(1 for s, _ in results.values() if s == "rejected")
    n_ok = sum(1 for s, _ in results.values() if s == "ok")
    print("%d cases (seed %d): %d accepted, %d rejected, %.1f s" % (len(cases), seed, n_ok, n_rejected,
                                                                     time.time() - start))
    # The fuzzer must do something: each family rejects some and accepts its benign mutations.
    for family in ["prm", "msh", "csv"]:
        rej = sum(st["rejected"] for k, st in stats.items() if k.startswith(family))
        if rej < 10:
            failures.append((None, family + ": only %d rejected cases: the mutations do not test anything" % rej))
    # The batch answer is the single-file answer: rerun some rejected cases alone.
    rng = random.Random(seed)
    rejected = [c for c in cases if results[c.index][0] == "rejected"]
    for c in rng.sample(rejected, min(6, len(rejected))):
        status, rc, out, sec = run_evar(evar, ["--check", c.prm], work, 60)
        first = results[c.index][1].strip().split("\n")[0].strip()
        if status != "rejected" or first not in out:
            failures.append((c, "alone: %s, exit %s, output lacks the batch message '%s': %s" %
                             (status, rc, first, out[-1500:])))
        else:
            print("alone %s: exit 1 with the same message (%.1f s)" % (c.prm, sec))
    for c, why in failures:
        print("FAIL " + (("%s (%s): " % (c.prm, c.kind)) if c else "") + why[:3000])
    if failures and keep is None:
        print("inputs kept in " + work)
    elif keep is None:
        shutil.rmtree(work, ignore_errors=True)
    print("%d failures, %.1f s" % (len(failures), time.time() - start))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
