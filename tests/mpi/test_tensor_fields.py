"""Symmetric tensor fields (d x d, stored as d (d + 1) / 2 components) through a run: the state,
the halo, the snapshots and their XDMF description, opened with VTK's own XDMF reader (the one
ParaView uses). Migration and the snapshot round trip of tensors on several ranks are in
test_decomposition.py and test_snapshot_io.py; here the strain-rate diagnostic carries one."""

import numpy as np
import pytest
from conftest import run_cli, vtk_xdmf_output

from sph_mpi.fields import tensor_components, tensor_index, tensor_labels
from sph_mpi.io import read_snapshot

pytestmark = pytest.mark.mpi
pytest.importorskip("vtkmodules.vtkIOXdmf2", reason="VTK is a test dependency (make env installs it)")


def test_tensor_layout_is_the_upper_triangle_row_by_row():
    assert [tensor_components(d) for d in (1, 2, 3)] == [1, 3, 6]
    assert tensor_labels(2) == ["xx", "xy", "yy"] and tensor_labels(3) == ["xx", "xy", "xz", "yy", "yz", "zz"]
    for d in (1, 2, 3):
        for a in range(d):
            for b in range(d):
                assert tensor_labels(d)[tensor_index(d, a, b)] == "xyz"[min(a, b)] + "xyz"[max(a, b)]


def _vtk_point_data(xdmf, t):
    from vtkmodules.util.numpy_support import vtk_to_numpy

    pd = vtk_xdmf_output(xdmf, t).GetPointData()
    return {pd.GetArray(i).GetName(): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}


def test_strain_rate_of_a_taylor_green_vortex_in_snapshots_and_in_vtk(tmp_path):
    """u = -U cos 2 pi x sin 2 pi y, v = U sin 2 pi x cos 2 pi y: D_xx = -D_yy = 2 pi U sin 2 pi x
    sin 2 pi y, D_xy = 0. On 2 ranks (periodic images and ghosts), written as a 2D tensor and read
    by VTK as the 3 x 3 tensor (xx, xy, 0; xy, yy, 0; 0, 0, 0)."""
    out = tmp_path / "tg"
    run_cli(2, "taylor_green_2d", "--set", "resolution=32", "--set", "output.fields=[velocity,strain_rate]",
            "--steps", "1", "--output", out, "-q", timeout=240)
    s = read_snapshot(sorted(out.glob("snapshot_*.h5"))[0])
    x, D = s.fields["position"], s.fields["strain_rate"]
    assert D.shape == (len(x), 3)
    exact = 2 * np.pi * np.sin(2 * np.pi * x[:, 0]) * np.sin(2 * np.pi * x[:, 1])
    scale = 2 * np.pi  # the largest |D|: within 4 % of it everywhere (measured 1.9 %, the kernel's smoothing
    # of a sine of 32 particles per wavelength, on the case's 0.1 dx jittered lattice)
    for got, want in ((D[:, 0], exact), (D[:, 2], -exact), (D[:, 1], 0 * exact)):
        assert np.abs(got - want).max() < 0.04 * scale, np.abs(got - want).max()
    arrays = _vtk_point_data(out / "snapshots.xdmf", s.time)
    t = arrays["strain_rate"]
    assert t.shape == (len(x), 9)
    full = np.stack([D[:, 0], D[:, 1], 0 * D[:, 0], D[:, 1], D[:, 2], 0 * D[:, 0], 0 * D[:, 0], 0 * D[:, 0],
                     0 * D[:, 0]], axis=1)
    order = np.argsort(s.fields["id"])
    assert np.array_equal(t[np.argsort(arrays["id"])], full[order])


def test_a_3d_tensor_is_an_xdmf_tensor6(tmp_path):
    out = tmp_path / "db3"
    run_cli(2, "dam_break_3d", "--set", "resolution=8", "--set", "output.fields=[strain_rate]", "--steps", "20",
            "--output", out, "-q", timeout=240)
    last = read_snapshot(sorted(out.glob("snapshot_*.h5"))[-1])
    D = last.fields["strain_rate"]
    assert D.shape[1] == 6 and np.abs(D).max() > 0
    assert 'AttributeType="Tensor6"' in (out / "snapshots.xdmf").read_text()
    arrays = _vtk_point_data(out / "snapshots.xdmf", last.time)
    t = arrays["strain_rate"][np.argsort(arrays["id"])].reshape(-1, 3, 3)
    D = D[np.argsort(last.fields["id"])]
    for a in range(3):
        for b in range(3):
            assert np.array_equal(t[:, a, b], D[:, tensor_index(3, a, b)]), (a, b)
