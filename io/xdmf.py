"""An XDMF 2 description of a snapshot series, so ParaView and VisIt open it without conversion.

One temporal collection; each snapshot is a grid with Polyvertex topology (one vertex per
particle), geometry from ``/particles/position`` and every other dataset as an attribute
(Scalar, or Vector for (N, dim) data). 1D positions are padded to XY with a zero ordinate.
The file is rewritten whole (temporary name, then rename) each time a snapshot is added, so a
reader never sees half of it.

Open ``snapshots.xdmf`` in ParaView (choose the "Xdmf Reader", not Xdmf3) and apply; the time
slider walks the series.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from xml.sax.saxutils import quoteattr

_NUMBER = {"f": "Float", "i": "Int", "u": "UInt"}


@dataclass
class SnapshotEntry:
    """What the XDMF needs of one snapshot: its file, time, step and each dataset's shape/dtype."""

    file: str                 # path relative to the XDMF file
    time: float
    step: int
    rows: int
    datasets: dict = field(default_factory=dict)   # name -> (trailing shape tuple, numpy dtype str)


def _data_item(file, name, rows, trailing, dtype):
    kind, size = dtype[1], int(dtype[2:])
    dims = " ".join(str(d) for d in (rows, *trailing))
    return (f'<DataItem Dimensions="{dims}" NumberType="{_NUMBER.get(kind, "Float")}" Precision="{size}" '
            f'Format="HDF">{file}:/particles/{name}</DataItem>')


def render(entries: list[SnapshotEntry], dim: int) -> str:
    out = ['<?xml version="1.0" ?>', '<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>', '<Xdmf Version="2.0">', "<Domain>",
           '<Grid Name="particles" GridType="Collection" CollectionType="Temporal">']
    for e in entries:
        pos_shape, pos_dtype = e.datasets["position"]
        out.append(f'<Grid Name={quoteattr(f"step {e.step}")} GridType="Uniform">')
        out.append(f'<Time Value="{e.time!r}"/>')
        out.append(f'<Topology TopologyType="Polyvertex" NumberOfElements="{e.rows}" NodesPerElement="1"/>')
        pos = _data_item(e.file, "position", e.rows, pos_shape, pos_dtype)
        if dim == 1:
            out.append('<Geometry GeometryType="XY"><DataItem ItemType="Function" Function="JOIN($0, 0*$0)" '
                       f'Dimensions="{e.rows} 2">{pos}</DataItem></Geometry>')
        else:
            out.append(f'<Geometry GeometryType="{"XY" if dim == 2 else "XYZ"}">{pos}</Geometry>')
        for name, (shape, dtype) in e.datasets.items():
            if name == "position":
                continue
            kind = "Vector" if shape == (dim,) and dim > 1 else "Scalar"
            out.append(f'<Attribute Name="{name}" AttributeType="{kind}" Center="Node">'
                       f'{_data_item(e.file, name, e.rows, shape, dtype)}</Attribute>')
        out.append("</Grid>")
    out += ["</Grid>", "</Domain>", "</Xdmf>", ""]
    return "\n".join(out)


def write_xdmf(path: str | os.PathLike, entries: list[SnapshotEntry], dim: int) -> None:
    """Write (replace) the series description atomically."""
    path = os.fspath(path)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(render(entries, dim))
    os.replace(tmp, path)
