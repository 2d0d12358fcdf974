#!/usr/bin/python3
"""Bad-input table (issue 15, item 6): each case is a small mutation of a
valid base case of this directory (cyl.prm: quarter cylinder, msh.prm: Gmsh
mesh, vessel.prm: Gmsh vessel with centreline and Hounsfield CSV, aaa.prm:
synthetic AAA) and a regular expression the message must match (it names the
parameter, file or line). Each case must end with exit code 1 (not a signal,
not an abort), print the expected message and finish within the timeout; the
base cases themselves must pass (exit 0; --check must write nothing into their
Output directory), so a case cannot pass by a broken base.
  bad_input_table.py EVAR [--mode check|run] [--only NAME] [--list]
--list prints the table (kind, name, expected message) in Markdown;
--markdown FILE writes the table with the message each case printed."""
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from evar_inputs import copy_base_files, read_base, run_evar, set_entry  # noqa: E402

TIMEOUT = 60


def msh_lines(edit):
    """A mutation of tube.msh by a function of its list of lines."""
    return lambda text: "\n".join(edit(text.split("\n")))


def elements_section(lines):
    i = lines.index("$Elements")
    return i + 2, lines.index("$EndElements")


def first_hex(lines):
    b, e = elements_section(lines)
    for k in range(b, e):
        if lines[k].split()[1] == "5":
            return k
    raise RuntimeError("no hex in tube.msh")


def set_hex_nodes(lines, nodes_of):
    k = first_hex(lines)
    f = lines[k].split()
    n_tags = int(f[2])
    head, nodes = f[:3 + n_tags], f[3 + n_tags:]
    lines[k] = " ".join(head + nodes_of(nodes))
    return lines


def drop_quads_with_tag(tag):
    def edit(lines):
        b, e = elements_section(lines)
        kept = [l for l in lines[b:e] if not (l.split()[1] == "3" and l.split()[3] == str(tag))]
        return lines[:b - 1] + [str(len(kept))] + kept + lines[e:]
    return edit


def set_node(index, coords):
    def edit(lines):
        b = lines.index("$Nodes") + 2
        lines[b + index] = str(index + 1) + " " + coords
        return lines
    return edit


def flatten_nodes(lines):
    """Every node to z = 0: the topology stays, every cell has zero volume."""
    b, e = lines.index("$Nodes") + 2, lines.index("$EndNodes")
    for k in range(b, e):
        f = lines[k].split()
        lines[k] = " ".join(f[:3] + ["0"])
    return lines


# (kind, name, base, edits, expected regex). Edits: ("set", "Sub/Entry", value),
# ("text", replace_from, replace_to) on the .prm, ("file", name, content or function of the old content).
CASES = [
    # Parameter file: types, numbers, lists, names.
    ("prm: wrong type (integer)", "integer_as_word", "cyl", [("set", "Mesh/Radial cells", "two")],
     r"Radial cells.*two|two.*Radial cells"),
    ("prm: wrong type (double)", "double_as_word", "cyl", [("set", "Mesh/Inner radius", "ten")],
     r"Inner radius"),
    ("prm: NaN", "nan_double", "cyl", [("set", "Mesh/Outer radius", "nan")], r"Outer radius"),
    ("prm: inf", "inf_double", "cyl", [("set", "Body tube/neo-Hooke/c", "inf")], r"\bc\b.*inf|inf.*\bc\b"),
    ("prm: overflowing number", "overflow_double", "cyl", [("set", "Mesh/Length", "1e999")], r"Length"),
    ("prm: NaN in a list of doubles", "nan_in_list", "cyl",
     [("set", "Mesh/Type", "block"), ("set", "Mesh/Block size", "1, nan, 1")], r"Block size"),
    ("prm: NaN load expression", "nan_load_function", "cyl", [("set", "Load lumen pressure/Value", "0/0")],
     r"Load lumen pressure/Value.*not finite"),
    ("prm: load expression that does not parse", "bad_load_function", "cyl",
     [("set", "Load lumen pressure/Value", "0.03*tt")], r"Load lumen pressure/Value|'0.03\*tt'"),
    ("prm: negative thickness", "negative_wall_thickness", "aaa", [("set", "Synthetic AAA/Wall thickness", "-1.5")],
     r"Wall thickness"),
    ("prm: zero thickness", "zero_wall_thickness", "aaa", [("set", "Synthetic AAA/Wall thickness", "0")],
     r"Wall thickness.*positive"),
    ("prm: negative diameter", "negative_lumen_diameter", "aaa", [("set", "Synthetic AAA/Lumen diameter", "-22.5")],
     r"Lumen diameter"),
    ("prm: inner radius above outer", "inner_above_outer", "cyl", [("set", "Mesh/Inner radius", "20")],
     r"Outer radius.*Inner radius"),
    ("prm: empty list of bodies", "empty_bodies", "cyl", [("set", "Bodies", "")], r"'Bodies' is empty"),
    ("prm: empty list of stages", "empty_stages", "cyl", [("set", "Stages", "")], r"'Stages' is empty"),
    ("prm: duplicate body names", "duplicate_body", "msh", [("set", "Bodies", "wall, wall")],
     r"'Bodies' names 'wall' twice"),
    ("prm: two bodies on one material id", "shared_material_id", "msh", [("set", "Body ilt/Material id", "1")],
     r"Body ilt/Material id.*Body wall|Material id = 1.*wall.*ilt|wall.*ilt.*Material id"),
    ("prm: body without cells", "body_without_cells", "cyl", [("set", "Body tube/Material id", "7")],
     r"Body tube/Material id.*7"),
    ("prm: cells without a body", "cells_without_body", "msh",
     [("set", "Bodies", "wall"), ("text", "subsection Body ilt\n  set Material id = 2\nend", "")],
     r"material id 2.*no body|no body.*material id 2"),
    ("prm: unknown stage type", "unknown_stage_type", "cyl", [("set", "Stage inflate/Type", "inflation")],
     r"Stage inflate/Type.*inflation"),
    ("prm: stage needing a missing stage", "deployment_without_placement", "cyl",
     [("set", "Stages", "deploy"), ("text", "subsection Stage inflate", "subsection Stage deploy"),
      ("set", "Stage deploy/Type", "deployment")],
     r"needs a placement stage"),
    ("prm: absurd step count", "absurd_step_count", "cyl", [("set", "Stage inflate/Number of steps", "1000000000")],
     r"Number of steps"),
    ("prm: negative end time", "negative_end_time", "cyl", [("set", "Stage inflate/End time", "-1")],
     r"Stage inflate/End time"),
    ("prm: unknown body in a stage", "unknown_held_body", "cyl", [("set", "Stage inflate/Held bodies", "stent")],
     r"Stage inflate/Held bodies.*stent"),
    ("prm: load on a surface the mesh lacks", "load_on_missing_surface", "cyl",
     [("set", "Load lumen pressure/Boundary ids", "42")], r"Load lumen pressure.*42"),
    ("prm: support on a surface the mesh lacks", "support_on_missing_surface", "cyl",
     [("set", "Dirichlet boundary conditions/Fixed components", "2: x, 3: y, 4: z, 42: z")],
     r"Fixed components.*42"),
    ("prm: misspelled entry", "misspelled_entry", "cyl", [("text", "set Inner radius", "set Iner radius")],
     r"Line <\d+> of file <case.prm>.*Iner radius"),
    ("prm: unknown step observer", "unknown_observer", "cyl", [("set", "Step observers", "history, bogus")],
     r"bogus"),
    # Memory: refused before allocation, with the estimate.
    ("memory: huge generated mesh", "huge_quarter_cylinder", "cyl",
     [("set", "Mesh/Circumferential cells", "1000000"), ("set", "Mesh/Radial cells", "1000")],
     r"Mesh.*cells.*GB.*memory|memory.*GB"),
    ("memory: too many refinements", "huge_refinement", "cyl", [("set", "Mesh/Global refinements", "8"),
                                                              ("set", "Mesh/Axial cells", "100")],
     r"Global refinements.*GB|GB.*Global refinements"),
    ("memory: synthetic AAA at 0.001 mm", "huge_synthetic_aaa", "aaa",
     [("set", "Synthetic AAA/Axial element size", "0.001"), ("set", "Synthetic AAA/Circumferential elements", "36"),
      ("set", "Synthetic AAA/Wall layers", "2"), ("set", "Synthetic AAA/ILT layers", "3")],
     r"Axial element size.*GB|GB.*Axial element size"),
    ("memory: 10^6 circumferential elements", "huge_circumferential", "aaa",
     [("set", "Synthetic AAA/Circumferential elements", "1000000")],
     r"Circumferential elements.*GB|GB.*Circumferential elements"),
    # Meshes.
    ("mesh: missing file", "missing_msh", "msh", [("set", "Mesh/File name", "nowhere.msh")], r"nowhere.msh"),
    ("mesh: empty file", "empty_msh", "msh", [("file", "tube.msh", "")], r"tube.msh"),
    ("mesh: garbage", "garbage_msh", "msh", [("file", "tube.msh", "this is not a mesh\n\x01\x02\x03 42\n")],
     r"tube.msh"),
    ("mesh: truncated", "truncated_msh", "msh", [("file", "tube.msh", lambda t: t[:len(t) * 2 // 3])],
     r"tube.msh.*line \d+"),
    ("mesh: element with an unknown node", "unknown_node", "msh",
     [("file", "tube.msh", msh_lines(lambda l: set_hex_nodes(l, lambda n: n[:-1] + ["99999"])))],
     r"tube.msh.*line \d+: element \d+ references node 99999"),
    ("mesh: NaN node coordinate", "nan_node", "msh", [("file", "tube.msh", msh_lines(set_node(0, "nan 0 0")))],
     r"tube.msh.*line 6: node 1 has the coordinate 'nan'"),
    ("mesh: missing physical surface", "missing_physical_surface", "msh",
     [("file", "tube.msh", msh_lines(drop_quads_with_tag(12)))], r"tube.msh.*physical surface|physical surface"),
    ("mesh: zero-volume cells", "flat_mesh", "msh", [("file", "tube.msh", msh_lines(flatten_nodes))],
     r"tube.msh.*cell \d+.*zero volume"),
    ("mesh: tangled (inverted) cell", "tangled_cell", "msh", [("file", "tube.msh", msh_lines(set_node(0, "30 0 0")))],
     r"tube.msh.*cell \d+.*inverted"),
    # CSV inputs (Gmsh vessel).
    ("CSV: missing column", "centreline_missing_column", "vessel",
     [("file", "centreline.csv", "x,y\n0,0\n0,10\n0,20\n0,30\n")], r"centreline.csv.*line"),
    ("CSV: NaN", "centreline_nan", "vessel", [("file", "centreline.csv", "x,y,z\n0,0,0\n0,nan,10\n0,0,20\n0,0,30\n")],
     r"centreline.csv.*line 3"),
    ("CSV: non-monotone centreline", "centreline_backwards", "vessel",
     [("file", "centreline.csv", "x,y,z\n0,0,0\n0,0,20\n0,0,10\n0,0,30\n")], r"centreline.csv.*line"),
    ("CSV: self-intersecting centreline", "centreline_self_intersecting", "vessel",
     [("file", "centreline.csv", "x,y,z\n" + "".join("%.6f,%.6f,0\n" % (10 * math.cos(math.radians(a)),
                                                                          10 * math.sin(math.radians(a)))
                                                      for a in range(0, 421, 60)))],
     r"centreline.csv.*intersects"),
    ("CSV: too few points", "centreline_one_point", "vessel", [("file", "centreline.csv", "x,y,z\n0,0,0\n")],
     r"centreline.csv"),
    ("CSV: repeated point", "centreline_repeated_point", "vessel",
     [("file", "centreline.csv", "x,y,z\n0,0,0\n0,0,10\n0,0,10\n0,0,30\n")], r"centreline.csv.*line"),
    ("CSV: missing value column", "hounsfield_missing_column", "vessel",
     [("file", "hounsfield.csv", "x,y,z\n0,11,5\n0,-11,5\n")], r"hounsfield.csv.*line"),
    ("CSV: empty file", "hounsfield_empty", "vessel", [("file", "hounsfield.csv", "")], r"hounsfield.csv"),
    ("CSV: landing zone beyond the centreline", "landing_beyond_centreline", "vessel",
     [("set", "Gmsh vessel/Proximal landing zone", "5, 100")], r"landing zone.*centreline"),
]


def apply(case, work):
    kind, name, base, edits, expect = case
    text = read_base(base + ".prm")
    for e in edits:
        if e[0] == "set":
            text = set_entry(text, e[1], e[2])
        elif e[0] == "text":
            assert e[1] in text, name + ": '" + e[1] + "' not in " + base + ".prm"
            text = text.replace(e[1], e[2])
    text = set_entry(text, "Output directory", "out_" + name)
    d = os.path.join(work, name)
    copy_base_files(d)
    for e in edits:
        if e[0] == "file":
            path = os.path.join(d, e[1])
            content = e[2]
            if callable(content):
                with open(path) as f:
                    content = content(f.read())
            with open(path, "w") as f:
                f.write(content)
    with open(os.path.join(d, "case.prm"), "w") as f:
        f.write(text)
    return d


def main():
    import re
    args = sys.argv[1:]
    if "--list" in args:
        print("| kind | case | the message matches |\n|---|---|---|")
        for kind, name, _, _, expect in CASES:
            print("| " + kind + " | `" + name + "` | `" + expect.replace("|", "\\|") + "` |")
        return 0
    evar = args[0]
    mode = args[args.index("--mode") + 1] if "--mode" in args else "check"
    only = args[args.index("--only") + 1] if "--only" in args else None
    cmd = ["--check", "case.prm"] if mode == "check" else ["case.prm"]
    work = tempfile.mkdtemp(prefix="bad_input_table_")
    failures = 0
    kinds = set()
    rows = []
    if only is None:
        for base in ["cyl", "msh", "vessel", "aaa"]:
            d = os.path.join(work, "base_" + base)
            copy_base_files(d)
            with open(os.path.join(d, "case.prm"), "w") as f:
                f.write(set_entry(read_base(base + ".prm"), "Output directory", "out"))
            status, rc, out, sec = run_evar(evar, cmd, d, TIMEOUT)
            # --check writes no output file (an earlier run's files stay).
            written = os.listdir(os.path.join(d, "out")) if os.path.isdir(os.path.join(d, "out")) else []
            ok = status == "ok" and (mode != "check" or not written)
            failures += not ok
            print(("ok  " if ok else "FAIL") + " base %-8s exit %s, %.1f s%s" %
                  (base, rc, sec, ", wrote " + " ".join(written) if written and mode == "check" else ""))
            if not ok:
                print(out[-3000:])
    for case in CASES:
        kind, name, base, edits, expect = case
        if only is not None and name != only:
            continue
        d = apply(case, work)
        status, rc, out, sec = run_evar(evar, cmd, d, TIMEOUT)
        found = re.search(expect, out, re.S) is not None
        ok = status == "rejected" and found
        failures += not ok
        kinds.add(kind)
        said = out[out.find("evar stopped:") + len("evar stopped:"):] if "evar stopped:" in out else out
        said = " ".join(said.split())
        rows.append("| " + kind + " | `" + name + "` | " + said[:400].replace("|", "\\|") + " |")
        print(("ok  " if ok else "FAIL") + " %-32s %-9s exit %s, %.1f s%s" %
              (name, status, rc, sec, "" if found else ", message lacks /" + expect + "/"))
        if not ok or only is not None:
            print("    " + out[-2500:].replace("\n", "\n    "))
    if "--markdown" in args:
        with open(args[args.index("--markdown") + 1], "w") as f:
            f.write("| kind | case (tests/hostile_input/bad_input_table.py) | message |\n|---|---|---|\n")
            f.write("\n".join(rows) + "\n")
    print("%d cases, %d kinds, %d failures" % (len(CASES), len(kinds), failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
