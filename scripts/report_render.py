"""3D renders (PNG) of the final states of the study runs (scripts/report.py).

The approach of scripts/render_evar.py: VTK reads the .pvtu (and warps it by
the displacement to the current configuration), matplotlib draws the
surfaces (mplot3d, Agg: no display). deal.II writes every cell as its own
patch (no shared points), so the body surfaces are found here: points merged
by position, the hexahedra's faces that belong to one cell only, with
outward normals (sign of the cell's volume), and the faces turned away from
the camera culled. All faces of a picture go into one Poly3DCollection so
that its depth sort is global.

Per run (last output of its series):
  <run>_contact_pressure.png   graft outer surface coloured by the nodal contact
                               pressure of the graft-vessel contact (MPa), grey
                               where it is 0; the vessel is not drawn
  <run>_vessel_von_mises.png   vessel cut open (the half behind the SG axis)
                               coloured by the cell von Mises stress (MPa), graft
                               (grey, transparent) and stent (red)
  <run>_sg_von_mises.png       free_sg only: stent coloured by von Mises, graft grey
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader  # noqa: E402

import report_data as rd  # noqa: E402

HEX_FACES = np.array([[0, 4, 7, 3], [1, 2, 6, 5], [0, 1, 5, 4], [3, 7, 6, 2], [0, 3, 2, 1], [4, 5, 6, 7]])
VTK_HEXAHEDRON = 12
ELEV, AZIM = 12.0, -90.0  # camera on the -y side, z up (the synthetic AAA bends in x-z)


def read_state(pvtu):
    r = vtkXMLPUnstructuredGridReader()
    r.SetFileName(pvtu)
    r.Update()
    g = r.GetOutput()
    pts = vtk_to_numpy(g.GetPoints().GetData()).astype(float)
    cells = g.GetCells()
    conn = vtk_to_numpy(cells.GetConnectivityArray())
    offs = vtk_to_numpy(cells.GetOffsetsArray())
    types = vtk_to_numpy(g.GetCellTypesArray())
    if not np.all(types == VTK_HEXAHEDRON) or not np.all(np.diff(offs) == 8):
        raise RuntimeError(f"{pvtu}: only linear hexahedra (VTK type 12) are supported, found types "
                           f"{sorted(set(types.tolist()))}")
    hexes = conn.reshape(-1, 8)
    pd = g.GetPointData()
    arrays = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    cd = g.GetCellData()
    cell_arrays = {cd.GetArrayName(i): vtk_to_numpy(cd.GetArray(i)) for i in range(cd.GetNumberOfArrays())}
    return pts, hexes, arrays, cell_arrays


def cell_field(hexes, arrays, cell_arrays, name):
    """Cell values of a deal.II cell field (cell data, or point data constant per patch)."""
    if name in cell_arrays:
        return np.asarray(cell_arrays[name], float)
    return np.asarray(arrays[name], float)[hexes[:, 0]]


def body_surface(pts, hexes, arrays, cell_arrays, body, point_fields=()):
    """Boundary quads of one body in the current configuration:
    (quads (m, 4, 3), outward unit normals (m, 3), cell index (m,), {field: face mean})."""
    ids = np.rint(cell_field(hexes, arrays, cell_arrays, "body_id")).astype(int)
    cells = np.nonzero(ids == body)[0]
    if len(cells) == 0:
        return None
    h = hexes[cells]
    ref = pts[h.reshape(-1)]
    # Merge the patches' points by reference position (positions of one body's nodes coincide there).
    key = np.round(ref / 1e-6).astype(np.int64)
    _, merged = np.unique(key, axis=0, return_inverse=True)
    merged = merged.reshape(-1, 8)
    faces = merged[:, HEX_FACES]  # (n, 6, 4) merged ids
    local = np.arange(len(cells) * 8).reshape(-1, 8)[:, HEX_FACES]  # (n, 6, 4) into the body's point list
    sig = np.sort(faces.reshape(-1, 4), axis=1)
    _, inv, counts = np.unique(sig, axis=0, return_inverse=True, return_counts=True)
    boundary = counts[inv] == 1
    cur = ref + arrays["displacement"][h.reshape(-1)]
    quads_local = local.reshape(-1, 4)[boundary]
    quads = cur[quads_local]
    cell_of = np.repeat(np.arange(len(cells)), 6)[boundary]
    # Outward normals: Newell's normal of the VTK face order, flipped for left-handed cells.
    c = cur.reshape(-1, 8, 3)
    vol = np.einsum("ij,ij->i", np.cross(c[:, 1] - c[:, 0], c[:, 3] - c[:, 0]), c[:, 4] - c[:, 0])
    n = np.zeros((len(quads), 3))
    for k in range(4):
        a, b = quads[:, k], quads[:, (k + 1) % 4]
        n += np.cross(a, b)
    n *= np.sign(vol[cell_of])[:, None]  # VTK hex faces are ordered outward for a right-handed cell
    n /= np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]
    values = {f: np.asarray(arrays[f], float)[h.reshape(-1)][quads_local].mean(axis=1)
              for f in point_fields if f in arrays}
    return quads, n, cells[cell_of], values


def camera():
    e, a = np.radians(ELEV), np.radians(AZIM)
    return np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])


def draw(polys, colours, title, png, cbar=None, limits_from=None):
    fig = plt.figure(figsize=(7, 8), dpi=110)
    ax = fig.add_subplot(111, projection="3d")
    ax.add_collection3d(Poly3DCollection(list(polys), facecolors=colours, edgecolors="none"))
    allp = np.vstack([p.reshape(-1, 3) for p in (limits_from if limits_from is not None else polys)])
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo).max()
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=ELEV, azim=AZIM)
    ax.set_xlabel("x (mm)")
    ax.set_yticks([])  # the viewing direction: its ticks would only crowd the picture
    ax.set_ylabel("y (view direction)")
    ax.set_zlabel("z (mm)")
    if cbar:
        cmap, lo_v, hi_v, label = cbar
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(lo_v, hi_v))
        fig.colorbar(sm, ax=ax, shrink=0.55, pad=0.1, label=label)
    ax.set_title(title, fontsize=10)
    fig.savefig(png, bbox_inches="tight")
    plt.close(fig)
    print(f"report: wrote {png}")


def render_state(pvtu, t, label, out_prefix, free_sg=False):
    pts, hexes, arrays, cell_arrays = read_state(pvtu)
    vm = cell_field(hexes, arrays, cell_arrays, "von_mises")
    pressure = next((n for n in arrays if n.endswith("_pressure")), None)
    view = camera()
    surf = {b: body_surface(pts, hexes, arrays, cell_arrays, b, [pressure] if pressure else [])
            for b in (rd.WALL, rd.ILT, rd.STENT, rd.GRAFT)}
    files = []
    if free_sg:
        if surf[rd.STENT] is None:
            return files
        polys, cols = [], []
        q, n, cell, _ = surf[rd.STENT]
        keep = n @ view > 0
        v = vm[cell[keep]]
        vmax = max(float(v.max()), 1e-30)
        cmap = plt.get_cmap("plasma")
        polys += list(q[keep])
        cols += list(cmap(np.clip(v / vmax, 0, 1)))
        if surf[rd.GRAFT] is not None:
            qg, ng, _, _ = surf[rd.GRAFT]
            kg = ng @ view > 0
            polys += list(qg[kg])
            cols += [(0.6, 0.6, 0.65, 0.25)] * int(kg.sum())
        png = f"{out_prefix}_sg_von_mises.png"
        draw(polys, cols, f"{label}: free SG at t = {t:g}\nstent coloured by von Mises stress, graft grey (transparent)",
             png, (cmap, 0, vmax, "stent von Mises stress (MPa)"))
        files.append({"file": os.path.basename(png), "kind": "render",
                      "title": f"{label}: stent von Mises stress of the free SG after predeformation"})
        return files

    # Graft contact pressure.
    if surf[rd.GRAFT] is not None and pressure:
        q, n, cell, vals = surf[rd.GRAFT]
        keep = n @ view > 0
        p = vals[pressure][keep]
        pmax = float(p.max()) if p.size and p.max() > 0 else 1.0
        cmap = plt.get_cmap("viridis")
        cols = cmap(np.clip(p / pmax, 0, 1))
        cols[p <= 0] = (0.82, 0.82, 0.82, 1.0)
        png = f"{out_prefix}_contact_pressure.png"
        draw(q[keep], cols, f"{label}: t = {t:g}\ngraft outer surface, contact pressure '{pressure}' (grey: 0)",
             png, (cmap, 0, pmax, "graft contact pressure, face mean of the nodal values (MPa)"))
        files.append({"file": os.path.basename(png), "kind": "render",
                      "title": f"{label}: contact pressure on the graft (last state, t = {t:g})"})
    # Vessel von Mises, cut open.
    vessel = [b for b in (rd.WALL, rd.ILT) if surf[b] is not None]
    if vessel:
        sg = [surf[b][0].reshape(-1, 3) for b in (rd.STENT, rd.GRAFT) if surf[b] is not None]
        centre = np.vstack(sg).mean(axis=0) if sg else pts.mean(axis=0)
        polys, cols, limits = [], [], []
        vv = np.concatenate([vm[surf[b][2]] for b in vessel])
        vmax = max(float(np.percentile(vv, 99)), 1e-30)
        cmap = plt.get_cmap("inferno")
        for b, alpha in ((rd.WALL, 1.0), (rd.ILT, 0.8)):
            if surf[b] is None:
                continue
            q, n, cell, _ = surf[b]
            limits.append(q.reshape(-1, 3))
            keep = (q[:, :, 1].mean(axis=1) > centre[1]) & (n @ view > 0)
            c = cmap(np.clip(vm[cell[keep]] / vmax, 0, 1))
            c[:, 3] = alpha
            polys += list(q[keep])
            cols += list(c)
        for b, c in ((rd.GRAFT, (0.75, 0.75, 0.85, 0.15)), (rd.STENT, (0.1, 0.6, 0.95, 1.0))):
            if surf[b] is None:
                continue
            q, n, _, _ = surf[b]
            keep = n @ view > 0
            polys += list(q[keep])
            cols += [c] * int(keep.sum())
        png = f"{out_prefix}_vessel_von_mises.png"
        draw(polys, cols, f"{label}: t = {t:g}\nvessel cut open (back half) coloured by von Mises stress, "
             "graft grey, stent blue", png, (cmap, 0, vmax, "vessel von Mises stress (MPa)"), limits_from=limits)
        files.append({"file": os.path.basename(png), "kind": "render",
                      "title": f"{label}: vessel von Mises stress (last state, t = {t:g})"})
    return files


def render_study(study, out):
    files = []
    for run in study.ok_runs():
        state = rd.last_state(study.run_dir(run))
        if state is None:
            study.note(f"{run['name']}: no solution.pvd to render")
            continue
        t, pvtu = state
        files += render_state(pvtu, t, f"{study.name}/{run['name']}", os.path.join(out, run["name"]),
                              free_sg=study.name == "free_sg")
    return files
