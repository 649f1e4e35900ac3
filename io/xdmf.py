"""An XDMF 2 description of a snapshot series, so ParaView and VisIt open it without conversion.

One temporal collection; each snapshot is a grid with Polyvertex topology (one vertex per
particle), geometry from ``/particles/position`` and every other dataset as an attribute:
Scalar; Vector for (N, dim) data; Tensor6 for a symmetric tensor, (N, 6) in 3D (stored in
XDMF's order xx, xy, xz, yy, yz, zz) and (N, 3) in 2D (xx, xy, yy, joined with zeros into
the Tensor6 layout, which is the form ParaView reads). 1D positions are padded to XY with a
zero ordinate.
A snapshot with whole datasets of a mesh (``/<group>/position``, ``/<group>/elements`` and
nodal fields, :func:`sph_mpi.io.snapshot.write_snapshot`) is a spatial collection of grids:
the particles and the mesh, its elements of the topology their node count names (Q9:
``Quadrilateral_9``, whose node order is Gmsh's and VTK's), each other dataset of the group an
attribute on its nodes.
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
    meshes: dict = field(default_factory=dict)     # group -> name -> (whole shape tuple, numpy dtype str)


# XDMF 2's topology of an element by its dimension and node count
TOPOLOGY = {(2, 3): "Triangle", (2, 4): "Quadrilateral", (2, 6): "Triangle_6", (2, 8): "Quadrilateral_8",
            (2, 9): "Quadrilateral_9", (3, 4): "Tetrahedron", (3, 8): "Hexahedron", (3, 10): "Tetrahedron_10",
            (3, 20): "Hexahedron_20", (3, 27): "Hexahedron_27"}


def _data_item(file, name, rows, trailing, dtype, group="particles"):
    kind, size = dtype[1], int(dtype[2:])
    dims = " ".join(str(d) for d in (rows, *trailing))
    return (f'<DataItem Dimensions="{dims}" NumberType="{_NUMBER.get(kind, "Float")}" Precision="{size}" '
            f'Format="HDF">{file}:/{group}/{name}</DataItem>')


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


def _attribute(name: str, item: str, rows: int, shape: tuple, dim: int) -> str:
    if dim == 3 and shape == (6,):  # a symmetric tensor: xx, xy, xz, yy, yz, zz is XDMF's own order
        return f'<Attribute Name="{name}" AttributeType="Tensor6" Center="Node">{item}</Attribute>'
    if dim == 2 and shape == (3,):  # xx, xy, yy: padded to Tensor6 with zero z components
        return (f'<Attribute Name="{name}" AttributeType="Tensor6" Center="Node">'
                f'{_tensor6_from_2d(item, rows)}</Attribute>')
    kind = "Vector" if shape == (dim,) and dim > 1 else "Scalar"
    return f'<Attribute Name="{name}" AttributeType="{kind}" Center="Node">{item}</Attribute>'


def _geometry(dim: int) -> str:
    return f'GeometryType="{"XY" if dim == 2 else "XYZ"}"'


def _particles(e: SnapshotEntry, dim: int, name: str, timed: bool) -> list[str]:
    """The particles' grid; ``timed``: it carries the snapshot's time (not inside a spatial collection)."""
    pos_shape, pos_dtype = e.datasets["position"]
    out = [f'<Grid Name={quoteattr(name)} GridType="Uniform">'] + ([f'<Time Value="{e.time!r}"/>'] if timed else [])
    out.append(f'<Topology TopologyType="Polyvertex" NumberOfElements="{e.rows}" NodesPerElement="1"/>')
    pos = _data_item(e.file, "position", e.rows, pos_shape, pos_dtype)
    if dim == 1:
        out.append('<Geometry GeometryType="XY"><DataItem ItemType="Function" Function="JOIN($0, 0*$0)" '
                   f'Dimensions="{e.rows} 2">{pos}</DataItem></Geometry>')
    else:
        out.append(f'<Geometry {_geometry(dim)}>{pos}</Geometry>')
    for field_name, (shape, dtype) in e.datasets.items():
        if field_name != "position":
            out.append(_attribute(field_name, _data_item(e.file, field_name, e.rows, shape, dtype), e.rows, shape, dim))
    return out + ["</Grid>"]


def _mesh(e: SnapshotEntry, group: str, dim: int) -> list[str]:
    datasets = e.meshes[group]
    (nodes, _), pos_dtype = datasets["position"]
    (cells, per_cell), cell_dtype = datasets["elements"]
    topology = TOPOLOGY[(dim, per_cell)]
    out = [f'<Grid Name={quoteattr(group)} GridType="Uniform">',
           f'<Topology TopologyType="{topology}" NumberOfElements="{cells}" NodesPerElement="{per_cell}">'
           f'{_data_item(e.file, "elements", cells, (per_cell,), cell_dtype, group)}</Topology>',
           f'<Geometry {_geometry(dim)}>{_data_item(e.file, "position", nodes, (dim,), pos_dtype, group)}</Geometry>']
    for name, (shape, dtype) in datasets.items():
        if name not in ("position", "elements"):
            item = _data_item(e.file, name, nodes, shape[1:], dtype, group)
            out.append(_attribute(name, item, nodes, shape[1:], dim))
    return out + ["</Grid>"]


def render(entries: list[SnapshotEntry], dim: int) -> str:
    out = ['<?xml version="1.0" ?>', '<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>', '<Xdmf Version="2.0">', "<Domain>",
           '<Grid Name="particles" GridType="Collection" CollectionType="Temporal">']
    for e in entries:
        step = f"step {e.step}"
        if e.meshes:  # the particles and each mesh, one spatial collection at this time
            out.append(f'<Grid Name={quoteattr(step)} GridType="Collection" CollectionType="Spatial">')
            out.append(f'<Time Value="{e.time!r}"/>')
            out += _particles(e, dim, "particles", timed=False)
            for group in e.meshes:
                out += _mesh(e, group, dim)
            out.append("</Grid>")
        else:
            out += _particles(e, dim, step, timed=True)
    out += ["</Grid>", "</Domain>", "</Xdmf>", ""]
    return "\n".join(out)


def write_xdmf(path: str | os.PathLike, entries: list[SnapshotEntry], dim: int) -> None:
    """Write (replace) the series description atomically."""
    path = os.fspath(path)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(render(entries, dim))
    os.replace(tmp, path)
