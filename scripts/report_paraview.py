"""ParaView scripts that open a run's deployed (last) state (scripts/report.py).

ParaView is not needed to write them. Per run of a study the report writes
paraview_<run>.py, a ParaView Python script:

    paraview --script=paraview_<run>.py            # the GUI, set up
    pvpython paraview_<run>.py --screenshot x.png  # offscreen picture
    pvpython paraview_<run>.py --save-state x.pvsm # a ParaView state file

It opens <run>/solution.pvd at its last time, warps by the displacement and
shows the vessel cut open (von Mises), the graft (contact pressure) and the
stent. When pvpython is on the PATH and DISPLAY is set (Debian's ParaView renders
through X; Xvfb will do) the report also runs it once with --save-state,
which writes paraview_<run>.pvsm (File > Load State in ParaView; the state
holds absolute paths).
"""
import os
import shutil
import subprocess

TEMPLATE = r'''# ParaView script written by scripts/report.py: the last state of run {run!r}
# of study {study!r} (evar output {pvd_abs}).
#   paraview --script={name}     or     pvpython {name} [--screenshot F.png] [--save-state F.pvsm]
import os
import sys

from paraview.simple import *  # noqa: F401,F403

REL, ABS = {pvd_rel!r}, {pvd_abs!r}
here = os.path.dirname(os.path.abspath(__file__)) if "__file__" in globals() else None
pvd = os.path.normpath(os.path.join(here, REL)) if here and os.path.exists(os.path.join(here, REL)) else ABS

reader = PVDReader(registrationName={reg!r}, FileName=pvd)
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues) if reader.TimestepValues else []
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
if times:
    scene.AnimationTime = times[-1]
warp = WarpByVector(registrationName="current configuration", Input=reader)
warp.Vectors = ["POINTS", "displacement"]


def body(name, lo, hi):
    t = Threshold(registrationName=name, Input=warp)
    t.Scalars = ["POINTS", "body_id"]  # deal.II writes cell fields per patch vertex
    if hasattr(t, "LowerThreshold"):
        t.LowerThreshold, t.UpperThreshold = lo, hi
        t.ThresholdMethod = "Between"
    else:
        t.ThresholdRange = [lo, hi]
    return t


vessel = body("vessel (wall, ILT)", 0.5, 2.5)
stent = body("stent", 2.5, 3.5)
graft = body("graft", 3.5, 4.5)
warp.UpdatePipeline(times[-1] if times else 0.0)
b = stent.GetDataInformation().GetBounds()
centre = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
cut = Clip(registrationName="vessel, back half", Input=vessel)
cut.ClipType = "Plane"
cut.ClipType.Origin = centre
cut.ClipType.Normal = [0.0, 1.0, 0.0]
if hasattr(cut, "Invert"):
    cut.Invert = 0  # keep y > centre: the half behind the stent-graft seen from -y

view = GetActiveViewOrCreate("RenderView")
shown = Show(cut, view)
ColorBy(shown, ("POINTS", "von_mises"))
shown.RescaleTransferFunctionToDataRange(True, False)
shown.SetScalarBarVisibility(view, True)
GetColorTransferFunction("von_mises").ApplyPreset("Inferno (matplotlib)", True)
g = Show(graft, view)
if {pressure!r}:
    ColorBy(g, ("POINTS", {pressure!r}))
    g.RescaleTransferFunctionToDataRange(True, False)
    g.SetScalarBarVisibility(view, True)
g.Opacity = 0.6


def bar(array, title, x):
    sb = GetScalarBar(GetColorTransferFunction(array), view)
    sb.Title, sb.ComponentTitle = title, ""
    sb.Orientation = "Horizontal"
    sb.WindowLocation = "Any Location"
    sb.Position = [x, 0.04]
    sb.ScalarBarLength = 0.4
    sb.TitleFontSize, sb.LabelFontSize = 14, 12
    sb.RangeLabelFormat = "%-#6.3g"
    sb.Visibility = 1


bar("von_mises", "vessel von Mises stress (MPa)", 0.05)
if {pressure!r}:
    bar({pressure!r}, "graft contact pressure (MPa)", 0.55)
s = Show(stent, view)
s.ColorArrayName = ["POINTS", ""]
s.DiffuseColor = [0.1, 0.6, 0.95]
s.AmbientColor = [0.1, 0.6, 0.95]
view.CameraPosition = [centre[0], centre[1] - 6 * max(b[1] - b[0], b[5] - b[4], 1.0), centre[2]]
view.CameraFocalPoint = centre
view.CameraViewUp = [0.0, 0.0, 1.0]
view.ResetCamera()
Render(view)

args = sys.argv[1:]
if "--screenshot" in args:
    SaveScreenshot(args[args.index("--screenshot") + 1], view, ImageResolution=[1000, 1000],
                   FontScaling="Do not scale fonts")
if "--save-state" in args:
    SaveState(args[args.index("--save-state") + 1])
'''


def write_scripts(study, out):
    files = []
    pvpython = shutil.which("pvpython")
    for run in study.ok_runs():
        pvd = os.path.join(study.run_dir(run), "solution.pvd")
        if not os.path.exists(pvd):
            continue
        pressure = ""
        try:
            import report_data as rd
            state = rd.last_state(study.run_dir(run))
            if state:
                pressure = next((n for n in rd.array_names(state[1])["point_data"] if n.endswith("_pressure")), "")
        except Exception:
            pass
        name = f"paraview_{run['name']}.py"
        path = os.path.join(out, name)
        with open(path, "w") as f:
            f.write(TEMPLATE.format(run=run["name"], study=study.name, name=name, pvd_abs=os.path.abspath(pvd),
                                    pvd_rel=os.path.relpath(pvd, out), reg=f"{study.name}/{run['name']}",
                                    pressure=pressure))
        files.append({"file": name, "kind": "paraview", "title": f"ParaView script: {run['name']}"})
        if pvpython and os.environ.get("DISPLAY"):
            pvsm = os.path.join(out, f"paraview_{run['name']}.pvsm")
            for _ in range(3):  # ParaView's X connection at start-up fails now and then (Xvfb): again
                r = subprocess.run([pvpython, path, "--save-state", pvsm], capture_output=True, text=True, timeout=600)
                if r.returncode == 0:
                    break
            if r.returncode == 0 and os.path.exists(pvsm):
                files.append({"file": os.path.basename(pvsm), "kind": "paraview", "title": f"ParaView state: {run['name']}"})
            else:
                err = [ln for ln in r.stderr.splitlines() if "ERR|" in ln or "Error" in ln] or r.stderr.splitlines()[-1:]
                study.note(f"pvpython could not write {os.path.basename(pvsm)} (3 tries): "
                           f"{' '.join(err[0].split())[-200:] if err else 'exit status ' + str(r.returncode)}")
    if files and not (pvpython and os.environ.get("DISPLAY")):
        why = "pvpython is not on the PATH" if not pvpython else "no DISPLAY (pvpython needs an X server, e.g. Xvfb)"
        print(f"report: {study.name}: {why}: wrote ParaView scripts (paraview --script=...), no .pvsm state files")
    return files
