"""Reading what an evar run writes, with the Python standard library only.

Used by scripts/report.py for the CSV part of the report, which must work
without numpy, matplotlib or VTK (doc/report.md): the observers' CSV files
(doc/results.md), the ParaView series (.pvd -> .pvtu -> .vtu pieces) and the
cell fields of a .vtu piece as deal.II writes them (XML, inline data, ascii or
base64 binary, optionally zlib-compressed as vtkZLibDataCompressor blocks).
"""
import base64
import csv
import json
import math
import os
import struct
import xml.etree.ElementTree as ET
import zlib

# Body ids of the EVAR model (modules/core/geometry_ids.h).
WALL, ILT, STENT, GRAFT = 1, 2, 3, 4
BODY_NAMES = {WALL: "wall", ILT: "ilt", STENT: "stent", GRAFT: "graft"}


def to_number(text):
    try:
        return float(text)
    except ValueError:
        return text


def read_csv(path):
    """Rows of a CSV file as dicts, numbers as floats (nan, inf included); [] if missing."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [{k: to_number(v) for k, v in row.items()} for row in csv.DictReader(f)]


def write_csv(path, rows, columns=None):
    """Write dict rows; columns default to the keys of the first row (then any new ones).
    Nothing is written for no rows and no columns (and an old file of that name is removed)."""
    if not rows and not columns:
        if os.path.exists(path):
            os.remove(path)
        return None
    if columns is None:
        columns = []
        for r in rows:
            for k in r:
                if k not in columns:
                    columns.append(k)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([fmt(r.get(c, "")) for c in columns])
    return path


def fmt(x):
    if isinstance(x, float):
        if math.isnan(x):
            return "nan"
        return repr(x) if math.isinf(x) else f"{x:.12g}"
    return x


def finite(x):
    return isinstance(x, float) and math.isfinite(x)


def mean_sd(values):
    """Mean and population SD (as tests/pipeline/evar_pipeline.cc), NaN for no values."""
    v = [x for x in values if finite(x)]
    if not v:
        return float("nan"), float("nan")
    m = sum(v) / len(v)
    return m, math.sqrt(max(0.0, sum((x - m) ** 2 for x in v) / len(v)))


def read_json(path, default=None):
    if not os.path.exists(path):
        return default
    with open(path) as f:
        return json.load(f)


# --------------------------------------------------------------------------
# Joins of the per-step CSV files.

def same_time(a, b):
    return abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))


def oversizing_at(results, stage, t):
    """The oversizing column of results.csv at the row of (stage, t); NaN if none."""
    for r in results:
        if r["stage"] == stage and same_time(r["t"], t):
            return r["oversizing"]
    return float("nan")


def join_on_step(rows, results):
    """rows (fixation.csv, vessel_stress.csv: stage, step, t, xi, ...) with the
    oversizing of results.csv at the same stage and t."""
    out = []
    for r in rows:
        j = dict(r)
        j["oversizing"] = oversizing_at(results, r["stage"], r["t"])
        out.append(j)
    return out


def stage_rows(rows, stage):
    return [r for r in rows if r.get("stage") == stage]


def last_row_of(rows, stage):
    rs = stage_rows(rows, stage)
    return rs[-1] if rs else None


# --------------------------------------------------------------------------
# ParaView series and .vtu pieces.

def pvd_datasets(pvd):
    """[(time, absolute file)] of a .pvd series, in order."""
    root = ET.parse(pvd).getroot()
    return [(float(d.get("timestep")), os.path.join(os.path.dirname(pvd), d.get("file")))
            for d in root.iter("DataSet")]


def pvtu_pieces(pvtu):
    root = ET.parse(pvtu).getroot()
    return [os.path.join(os.path.dirname(pvtu), p.get("Source")) for p in root.iter("Piece")]


_TYPES = {"Float32": "f", "Float64": "d", "Int8": "b", "UInt8": "B", "Int16": "h", "UInt16": "H",
          "Int32": "i", "UInt32": "I", "Int64": "q", "UInt64": "Q"}


def _b64(text):
    return base64.b64decode(text + "=" * (-len(text) % 4))


def _decode_array(node, compressed, header_type, endian):
    """Values of one inline <DataArray> (list of numbers, components interleaved)."""
    kind = _TYPES[node.get("type")]
    size = struct.calcsize(kind)
    fmt_ = node.get("format", "ascii")
    text = "".join((node.text or "").split())
    if fmt_ == "ascii":
        return [to_number(x) for x in (node.text or "").split()]
    if fmt_ != "binary":
        raise ValueError(f"DataArray format '{fmt_}' is not supported (appended data)")
    h = struct.calcsize(header_type)
    if compressed:
        # Header [n_blocks, block size, last block size, compressed sizes...],
        # base64-encoded on its own, then the compressed blocks.
        first = _b64(text[:4 * math.ceil(3 * h / 3)])
        n_blocks = struct.unpack(endian + header_type, first[:h])[0]
        head_len = 4 * math.ceil((3 + n_blocks) * h / 3)
        header = struct.unpack(endian + header_type * (3 + n_blocks), _b64(text[:head_len])[:(3 + n_blocks) * h])
        data = _b64(text[head_len:])
        raw, pos = b"", 0
        for c in header[3:]:
            raw += zlib.decompress(data[pos:pos + c])
            pos += c
    else:
        # One base64 stream [n_bytes, data] or header and data encoded apart.
        whole = _b64(text)
        n = struct.unpack(endian + header_type, whole[:h])[0]
        raw = whole[h:h + n]
        if len(raw) != n:
            head_len = 4 * math.ceil(h / 3)
            raw = _b64(text[head_len:])[:struct.unpack(endian + header_type, _b64(text[:head_len])[:h])[0]]
    count = len(raw) // size
    return list(struct.unpack(endian[0] + kind * count, raw[:count * size]))


def read_vtu(path, names=None):
    """A .vtu piece: {'points': [x, y, z, ...], 'connectivity', 'offsets', 'types',
    'point_data': {name: (values, n_components)}, 'cell_data': {...}}.
    names: only these data arrays (None: all)."""
    root = ET.parse(path).getroot()
    compressed = root.get("compressor") is not None
    header_type = _TYPES[root.get("header_type", "UInt32")]
    endian = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    piece = root.find("UnstructuredGrid/Piece")
    out = {"point_data": {}, "cell_data": {}}
    pts = piece.find("Points/DataArray")
    out["points"] = _decode_array(pts, compressed, header_type, endian)
    for a in piece.find("Cells").findall("DataArray"):
        out[a.get("Name")] = _decode_array(a, compressed, header_type, endian)
    for section, key in (("PointData", "point_data"), ("CellData", "cell_data")):
        s = piece.find(section)
        if s is None:
            continue
        for a in s.findall("DataArray"):
            if names is not None and a.get("Name") not in names:
                continue
            out[key][a.get("Name")] = (_decode_array(a, compressed, header_type, endian),
                                       int(a.get("NumberOfComponents", "1")))
    return out


def cell_values(piece, name):
    """Per-cell values of a field deal.II wrote as cell data: as CellData, or as
    point data constant on each patch (its first vertex's value)."""
    if name in piece["cell_data"]:
        return piece["cell_data"][name][0]
    values, nc = piece["point_data"][name]
    starts = [0] + piece["offsets"][:-1]
    return [values[int(s) * nc] for s in starts]


def body_maxima(pvtu, field, bodies=(STENT, GRAFT, WALL, ILT)):
    """Largest cell value of `field` per body id over all pieces of a .pvtu: {body: max}.
    The field values are cell averages over the quadrature points (CellResults)."""
    best = {}
    for vtu in pvtu_pieces(pvtu):
        p = read_vtu(vtu, names={field, "body_id"})
        ids = cell_values(p, "body_id")
        vals = cell_values(p, field)
        for b, v in zip(ids, vals):
            b = int(round(b))
            if b in bodies and finite(float(v)):
                best[b] = max(best.get(b, -math.inf), float(v))
    return best


def array_names(pvtu):
    """Point and cell data array names of a .pvtu (from its header)."""
    root = ET.parse(pvtu).getroot()
    g = root.find("PUnstructuredGrid")
    names = {"point_data": [], "cell_data": []}
    for section, key in (("PPointData", "point_data"), ("PCellData", "cell_data")):
        s = g.find(section)
        if s is not None:
            names[key] = [a.get("Name") for a in s.findall("PDataArray")]
    return names


def last_state(run_dir, stage=None):
    """(time, .pvtu) of the last output of a run (of one stage's series if given); None if none."""
    pvd = os.path.join(run_dir, "solution.pvd" if stage is None else f"solution_{stage.replace(' ', '_')}.pvd")
    if not os.path.exists(pvd):
        return None
    sets = pvd_datasets(pvd)
    return sets[-1] if sets else None
