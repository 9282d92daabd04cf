"""ParaView's own reader on a shatter result (run by tools/paraview-check.sh under pvbatch).

    pvbatch tools/paraview_check.py RESULT.xdmf RESULT.h5 OUT_DIR

Opens the .xdmf with ParaView's XDMF reader and checks what it reports against the HDF5
file: the frame times, the two temporal collections (triangles, joints) with their point and
cell counts, the arrays and their components, and the last frame's max principal stress and
joint damage value by value. Renders the last frame's max principal stress and the joints
coloured by damage to OUT_DIR/paraview_stress.png and OUT_DIR/paraview_damage.png. Exits 1
on any mismatch; the wrapper also fails on any reader error ParaView prints.
"""
import os
import sys

import h5py
import numpy as np
from paraview import servermanager
from paraview.simple import (ColorBy, CreateView, ExtractBlock, GetColorTransferFunction, Hide, Render,
                             SaveScreenshot, Show, XDMFReader)
from vtkmodules.util.numpy_support import vtk_to_numpy

if len(sys.argv) != 4 or sys.argv[1] in ("-h", "--help"):
    sys.exit(__doc__)
xdmf, h5, out = sys.argv[1], sys.argv[2], sys.argv[3]
failures = []


def expect(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


with h5py.File(h5, "r") as f:
    groups = sorted(f["/frames"].keys())
    times = np.array([float(f["/frames/" + g].attrs["time"]) for g in groups])
    n_nodes, n_tri = f["/mesh/nodes"].shape[0], f["/mesh/triangles"].shape[0]
    n_joints = f["/mesh/joints"].shape[0]
    last = "/frames/" + groups[-1]
    stress_h5 = f[last + "/triangles/max_principal_stress"][:]
    damage_h5 = f[last + "/joints/damage"][:]

reader = XDMFReader(FileNames=[xdmf])
reader.UpdatePipelineInformation()
pv_times = np.array(reader.TimestepValues)
expect(len(pv_times) == len(times), "time steps: ParaView %d, the file %d frames" % (len(pv_times), len(times)))
expect(len(pv_times) == len(times) and np.allclose(pv_times, times, rtol=1e-12, atol=0), "the frame times agree")
expect(set(reader.CellArrayStatus) >= {"stress", "max_principal_stress", "fragment", "damage", "broken"},
       "cell arrays %s" % list(reader.CellArrayStatus))
expect("velocity" in reader.PointArrayStatus, "point arrays %s" % list(reader.PointArrayStatus))

reader.UpdatePipeline(pv_times[-1])
data = servermanager.Fetch(reader)
blocks = {data.GetMetaData(i).Get(data.NAME()): data.GetBlock(i) for i in range(data.GetNumberOfBlocks())}
expect(set(blocks) == {"triangles", "joints"}, "blocks %s" % sorted(blocks))
tri, joints = blocks.get("triangles"), blocks.get("joints")
if tri is not None and joints is not None:
    expect(tri.GetNumberOfPoints() == n_nodes and tri.GetNumberOfCells() == n_tri,
           "triangles: %d points, %d cells (the file: %d nodes, %d triangles)" %
           (tri.GetNumberOfPoints(), tri.GetNumberOfCells(), n_nodes, n_tri))
    expect(joints.GetNumberOfCells() == n_joints, "joints: %d cells (the file: %d joints)" %
           (joints.GetNumberOfCells(), n_joints))
    expect(tri.GetCellData().GetArray("stress").GetNumberOfComponents() == 3, "stress has 3 components")
    s = vtk_to_numpy(tri.GetCellData().GetArray("max_principal_stress"))
    expect(np.array_equal(s, stress_h5), "last frame: max principal stress equals the file's, cell by cell")
    d = vtk_to_numpy(joints.GetCellData().GetArray("damage"))
    expect(np.array_equal(d, damage_h5), "last frame: joint damage equals the file's, joint by joint (max %.3g)" %
           damage_h5.max())

os.makedirs(out, exist_ok=True)
view = CreateView("RenderView")
view.ViewSize = [1800, 420]
view.OrientationAxesVisibility = 0
view.ViewTime = pv_times[-1]
for name, array, block, path in (("stress", "max_principal_stress", "triangles", "paraview_stress.png"),
                                 ("damage", "damage", "joints", "paraview_damage.png")):
    part = ExtractBlock(Input=reader, Selectors=["/Root/" + block])
    display = Show(part, view)
    ColorBy(display, ("CELLS", array))
    display.SetScalarBarVisibility(view, True)
    if array == "damage":
        display.LineWidth = 2.0
    lut = GetColorTransferFunction(array)
    lut.ApplyPreset("Cool to Warm" if array != "damage" else "Inferno (matplotlib)", True)
    lut.RescaleTransferFunction(*((0.0, 1.0) if array == "damage" else (-4e7, 4e7)))
    Render(view)  # the first render resets the camera; the view is set after it
    # The middle 0.24 m of the beam, where the impactor struck.
    view.CameraPosition = [0.0, 0.01, 1.0]
    view.CameraFocalPoint = [0.0, 0.01, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.028
    Render(view)
    SaveScreenshot(os.path.join(out, path), view, ImageResolution=[1800, 420])
    expect(os.path.getsize(os.path.join(out, path)) > 10000, "rendered %s (%s)" % (path, name))
    Hide(part, view)

print("%d failures" % len(failures))
sys.stdout.flush()
# Leave without ParaView's teardown: under Xvfb, Debian's build releases its GLX context after
# the display is gone and exits 1 with GLXBadContext although every render above succeeded.
os._exit(1 if failures else 0)
