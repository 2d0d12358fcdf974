#!/usr/bin/python3
"""Render a stage of an EVAR run as a PNG: the deformed vessel cut open along
its centreline plane (coloured by von Mises stress), the graft and the stent.

    /usr/bin/python3 scripts/render_evar.py output/evar_demo [stage] [out.png]

stage: the name of a stage's series (default: deployment), i.e. the last
step of <output>/solution_<stage>.pvd. Needs Debian's python3-vtk9 (reading
only) and python3-matplotlib (drawing, no display needed).
"""
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkDataObject  # noqa: E402
from vtkmodules.vtkFiltersCore import vtkThreshold  # noqa: E402
from vtkmodules.vtkFiltersGeneral import vtkWarpVector  # noqa: E402
from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader  # noqa: E402

# Body ids of the EVAR model (modules/core/geometry_ids.h).
WALL, ILT, STENT, GRAFT = 1, 2, 3, 4


def last_file(pvd):
    root = ET.parse(pvd).getroot()
    sets = root.findall(".//DataSet")
    if not sets:
        sys.exit(f"render_evar: {pvd} lists no data set")
    return os.path.join(os.path.dirname(pvd), sets[-1].get("file")), float(sets[-1].get("timestep"))


def surface(grid, body):
    """Outer surface of the cells of one body, deformed: (points, faces, von Mises per face)."""
    th = vtkThreshold()
    th.SetInputData(grid)
    # deal.II writes cell data per patch vertex (point data, constant on a cell).
    th.SetInputArrayToProcess(0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, "body_id")
    th.SetLowerThreshold(body - 0.5)
    th.SetUpperThreshold(body + 0.5)
    th.SetThresholdFunction(vtkThreshold.THRESHOLD_BETWEEN)
    th.Update()
    sf = vtkDataSetSurfaceFilter()
    sf.SetInputConnection(th.GetOutputPort())
    sf.Update()
    poly = sf.GetOutput()
    if poly.GetNumberOfPoints() == 0:
        return None
    pts = vtk_to_numpy(poly.GetPoints().GetData()).copy()
    conn = vtk_to_numpy(poly.GetPolys().GetConnectivityArray())
    offs = vtk_to_numpy(poly.GetPolys().GetOffsetsArray())
    faces = [conn[offs[i]:offs[i + 1]] for i in range(len(offs) - 1)]
    vm_points = vtk_to_numpy(poly.GetPointData().GetArray("von_mises"))
    vm = np.array([vm_points[f].mean() for f in faces])
    return pts, faces, vm


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else "output/evar_demo"
    stage = sys.argv[2] if len(sys.argv) > 2 else "deployment"
    png = sys.argv[3] if len(sys.argv) > 3 else os.path.join(out_dir, f"{stage.replace(' ', '_')}.png")
    pvd = os.path.join(out_dir, f"solution_{stage.replace(' ', '_')}.pvd")
    if not os.path.exists(pvd):
        sys.exit(f"render_evar: no {pvd} (is '{stage}' a stage of the run, with output on?)")
    pvtu, t = last_file(pvd)
    reader = vtkXMLPUnstructuredGridReader()
    reader.SetFileName(pvtu)
    reader.Update()
    grid = reader.GetOutput()
    grid.GetPointData().SetActiveVectors("displacement")
    warp = vtkWarpVector()
    warp.SetInputData(grid)
    warp.SetScaleFactor(1.0)
    warp.Update()
    deformed = warp.GetOutput()

    parts = {b: surface(deformed, b) for b in (WALL, ILT, STENT, GRAFT)}
    sg = np.vstack([parts[b][0] for b in (STENT, GRAFT) if parts[b] is not None])
    centre = sg.mean(axis=0)
    # The cut: the vessel's back half, behind the plane through the SG's
    # centre that contains the model's bend (the synthetic AAA bends in x-z).
    fig = plt.figure(figsize=(9, 10), dpi=130)
    ax = fig.add_subplot(111, projection="3d")
    vmax = 0.0
    for b in (WALL, ILT):
        if parts[b] is not None:
            vmax = max(vmax, np.percentile(parts[b][2], 98))
    cmap = plt.get_cmap("viridis")
    for b, alpha in ((WALL, 0.55), (ILT, 0.35)):
        if parts[b] is None:
            continue
        pts, faces, vm = parts[b]
        keep = [i for i, f in enumerate(faces) if pts[f, 1].mean() > centre[1]]
        polys = [pts[faces[i]] for i in keep]
        colours = cmap(np.clip(vm[keep] / vmax, 0, 1))
        colours[:, 3] = alpha
        ax.add_collection3d(Poly3DCollection(polys, facecolors=colours, edgecolors="none"))
    if parts[GRAFT] is not None:
        pts, faces, _ = parts[GRAFT]
        ax.add_collection3d(Poly3DCollection([pts[f] for f in faces], facecolors=(0.85, 0.85, 0.9, 0.35),
                                             edgecolors=(0.5, 0.5, 0.6, 0.25), linewidths=0.2))
    if parts[STENT] is not None:
        pts, faces, _ = parts[STENT]
        ax.add_collection3d(Poly3DCollection([pts[f] for f in faces], facecolors=(0.75, 0.1, 0.1, 1.0),
                                             edgecolors="none"))
    allp = np.vstack([parts[b][0] for b in parts if parts[b] is not None])
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo).max()
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.view_init(elev=10, azim=-90)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, vmax))
    fig.colorbar(sm, ax=ax, shrink=0.5, pad=0.08, label="vessel von Mises stress (MPa)")
    ax.set_title(f"{os.path.basename(os.path.normpath(out_dir))}: end of stage '{stage}' (t = {t:g})\n"
                 "vessel cut open (back half, wall and ILT), graft (grey), stent (red)")
    fig.savefig(png, bbox_inches="tight")
    print(f"render_evar: wrote {png}")


if __name__ == "__main__":
    main()
