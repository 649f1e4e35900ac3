"""An XDMF 2 description of a snapshot series, so ParaView and VisIt open it without conversion.

One temporal collection; each snapshot is a grid with Polyvertex topology (one vertex per
particle), geometry from ``/particles/position`` and every other dataset as an attribute:
Scalar; Vector for (N, dim) data; Tensor6 for a symmetric tensor, (N, 6) in 3D (stored in
XDMF's order xx, xy, xz, yy, yz, zz) and (N, 3) in 2D (xx, xy, yy, joined with zeros into
the Tensor6 layout, which is the form ParaView reads). 1D positions are padded to XY with a
zero ordinate.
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


def _column(item: str, rows: int, c: int) -> str:
    """Column c of an (rows, 3) dataset: a HyperSlab (start, stride, count per axis)."""
    return (f'<DataItem ItemType="HyperSlab" Dimensions="{rows} 1" Type="HyperSlab">'
            f'<DataItem Dimensions="3 2" Format="XML">0 {c} 1 1 {rows} 1</DataItem>{item}</DataItem>')


def _tensor6_from_2d(item: str, rows: int) -> str:
    """A 2D symmetric tensor (xx, xy, yy) as the Tensor6 (xx, xy, xz, yy, yz, zz) readers expect:
    six items interlaced by JOIN, the z ones zero. (Xdmf's reader takes each argument of JOIN as
    a DataItem: an expression such as 0*$0 in the argument list is read wrongly.)"""
    xx, xy, yy = (_column(item, rows, c) for c in range(3))
    zero = f'<DataItem ItemType="Function" Function="0*$0" Dimensions="{rows} 1">{xx}</DataItem>'
    return (f'<DataItem ItemType="Function" Function="JOIN($0, $1, $2, $3, $4, $5)" Dimensions="{rows} 6">'
            f'{xx}{xy}{zero}{yy}{zero}{zero}</DataItem>')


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
            item = _data_item(e.file, name, e.rows, shape, dtype)
            if dim == 3 and shape == (6,):  # a symmetric tensor: xx, xy, xz, yy, yz, zz is XDMF's own order
                out.append(f'<Attribute Name="{name}" AttributeType="Tensor6" Center="Node">{item}</Attribute>')
            elif dim == 2 and shape == (3,):  # xx, xy, yy: padded to Tensor6 with zero z components
                out.append(f'<Attribute Name="{name}" AttributeType="Tensor6" Center="Node">'
                           f'{_tensor6_from_2d(item, e.rows)}</Attribute>')
            else:
                kind = "Vector" if shape == (dim,) and dim > 1 else "Scalar"
                out.append(f'<Attribute Name="{name}" AttributeType="{kind}" Center="Node">{item}</Attribute>')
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
