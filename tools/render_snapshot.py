#!/usr/bin/env pvpython
# render_snapshot.py - render one DEM snapshot of a propcond store to PNG with
# ParaView, offscreen: particles as spheres of their own radius, coloured by
# size (or by their largest contact force), and the contact-force network as
# tubes whose radius is proportional to the normal force.
#
#   xvfb-run -a pvbatch tools/render_snapshot.py RUN.h5 [-o snap.png] [--snapshot s03]
#            [--group /run] [--color radius|max_contact_force] [--size 800x600]
#
# Debian's ParaView 5.11 renders through X (no EGL/OSMesa build): without a display
# run it under xvfb-run (package xvfb). The snapshot is read with h5py from
# GROUP/snapshots/NAME (docs/dem.md): positions, radius, max_contact_force,
# contacts (pairs of particle indices), contact_force (normal force per pair).
# Default snapshot: the last one (highest stress). Exit: 0 ok, 2 bad input.
import argparse
import sys

import h5py
import numpy as np


def parse():
    p = argparse.ArgumentParser(description="render a propcond DEM snapshot to PNG (ParaView, offscreen)")
    p.add_argument("store")
    p.add_argument("-o", "--output", default="snapshot.png")
    p.add_argument("--snapshot", help="snapshot group name, e.g. s03 (default: the last)")
    p.add_argument("--group", default="/run", help="run group (a grid point: /points/<hash>)")
    p.add_argument("--color", default="radius", choices=["radius", "max_contact_force"])
    p.add_argument("--size", default="800x600")
    return p.parse_args()


def load(a):
    try:
        f = h5py.File(a.store, "r")
    except OSError as e:
        sys.exit("render_snapshot: %s: not a readable HDF5 store (%s)" % (a.store, e))
    with f:
        sg = a.group.rstrip("/") + "/snapshots"
        if sg not in f or len(f[sg]) == 0:
            sys.exit("render_snapshot: %s has no snapshots under %s" % (a.store, sg))
        names = sorted(f[sg])
        name = a.snapshot or names[-1]
        if name not in f[sg]:
            sys.exit("render_snapshot: no snapshot %s (have: %s)" % (name, ", ".join(names)))
        g = f[sg][name]
        snap = {k: np.asarray(g[k]) for k in ("positions", "radius", "max_contact_force", "contacts", "contact_force")}
        snap["stress_MPa"] = float(g.attrs.get("stress_platen_Pa", np.nan)) / 1e6
        snap["name"] = name
    snap["positions"] = snap["positions"].reshape(-1, 3)
    snap["contacts"] = snap["contacts"].reshape(-1, 2)
    return snap


def main():
    a = parse()
    s = load(a)
    w, h = (int(v) for v in a.size.lower().split("x"))
    from paraview import simple as pv
    from vtkmodules.util import numpy_support as ns
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

    def polydata(points, lines=None, arrays=()):
        pd = vtkPolyData()
        pts = vtkPoints()
        pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True))
        pd.SetPoints(pts)
        cells = vtkCellArray()
        if lines is None:
            for i in range(len(points)):
                cells.InsertNextCell(1)
                cells.InsertCellPoint(i)
            pd.SetVerts(cells)
        else:
            for i, j in lines:
                cells.InsertNextCell(2)
                cells.InsertCellPoint(int(i))
                cells.InsertCellPoint(int(j))
            pd.SetLines(cells)
        for name, v in arrays:
            arr = ns.numpy_to_vtk(np.ascontiguousarray(v, dtype=np.float64), deep=True)
            arr.SetName(name)
            pd.GetPointData().AddArray(arr)
        return pd

    def source(pd):
        src = pv.PVTrivialProducer()
        src.GetClientSideObject().SetOutput(pd)
        return src

    x, r = s["positions"], s["radius"]
    part = source(polydata(x, arrays=[("radius", r), ("diameter_mm", 2e3 * r),
                                      ("max_contact_force", s["max_contact_force"])]))
    glyph = pv.Glyph(Input=part, GlyphType="Sphere")
    glyph.OrientationArray = ["POINTS", "No orientation array"]
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0  # the sphere glyph has radius 0.5: scale 2r gives radius r
    glyph.GlyphMode = "All Points"
    glyph.GlyphType.ThetaResolution = 24
    glyph.GlyphType.PhiResolution = 16

    view = pv.CreateRenderView()
    view.ViewSize = [w, h]
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 0
    gd = pv.Show(glyph, view)
    cname = "diameter_mm" if a.color == "radius" else "max_contact_force"
    pv.ColorBy(gd, ("POINTS", cname))
    lut = pv.GetColorTransferFunction(cname)
    lut.ApplyPreset("Viridis (matplotlib)", True)
    gd.Opacity = 0.3  # see the force chains through the grains
    bar = pv.GetScalarBar(lut, view)
    bar.Title = "particle diameter, mm" if a.color == "radius" else "largest contact force, N"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.WindowLocation = "Any Location"
    bar.Position = [0.83, 0.06]
    bar.ScalarBarLength = 0.3
    gd.SetScalarBarVisibility(view, True)

    # force network: each contact its own two points, so that each tube has
    # one radius: proportional to its normal force (largest = 0.4 x the mean radius)
    c, fn = s["contacts"], s["contact_force"]
    if len(c) and len(fn) == len(c) and np.nanmax(fn) > 0:
        keep = fn > 0
        c, fn = c[keep], fn[keep]
        pts = np.empty((2 * len(c), 3))
        pts[0::2], pts[1::2] = x[c[:, 0]], x[c[:, 1]]
        rad = np.repeat(0.4 * r.mean() * fn / fn.max(), 2)
        force = np.repeat(fn, 2)
        net = source(polydata(pts, lines=[(2 * k, 2 * k + 1) for k in range(len(c))],
                              arrays=[("tube_radius", rad), ("normal_force", force)]))
        net_pd = pv.SetActiveSource(net)
        tube = pv.Tube(Input=net)
        tube.Scalars = ["POINTS", "tube_radius"]
        tube.VaryRadius = "By Absolute Scalar"
        tube.Radius = 0.4 * r.mean()
        tube.NumberofSides = 10
        td = pv.Show(tube, view)
        pv.ColorBy(td, ("POINTS", "normal_force"))
        flut = pv.GetColorTransferFunction("normal_force")
        flut.ApplyPreset("Reds", True)
        try:  # dark = strong
            flut.InvertTransferFunction()
        except AttributeError:
            pass
        fbar = pv.GetScalarBar(flut, view)
        fbar.Title = "normal force, N"
        fbar.ComponentTitle = ""
        fbar.TitleColor = fbar.LabelColor = [0, 0, 0]
        fbar.WindowLocation = "Any Location"
        fbar.Position = [0.02, 0.06]
        fbar.ScalarBarLength = 0.3
        td.SetScalarBarVisibility(view, True)
        del net_pd

    text = pv.Text(Text="%s, snapshot %s at %.1f MPa: %d particles, %d contacts\n"
                        "spheres: particles (colour = %s); tubes: contact forces (width and colour = normal force)"
                   % (a.store, s["name"], s["stress_MPa"], len(r), len(s["contacts"]),
                      "diameter" if a.color == "radius" else "largest contact force"))
    tdisp = pv.Show(text, view)
    tdisp.Color = [0, 0, 0]
    tdisp.FontSize = 12
    tdisp.WindowLocation = "Upper Center"

    pv.Render(view)  # paraview.simple resets the camera at a view's first render: set it after
    view.CameraFocalPoint = list(x.mean(axis=0))
    view.CameraViewUp = [0, 0, 1]
    span = max(np.ptp(x[:, 0]), np.ptp(x[:, 2]), 1e-12)
    view.CameraPosition = list(x.mean(axis=0) + span * np.array([1.75, -1.2, 0.95]))
    view.CameraViewAngle = 30
    pv.Render(view)
    pv.SaveScreenshot(a.output, view, ImageResolution=[w, h])
    print("render_snapshot: wrote %s (%s at %.1f MPa)" % (a.output, s["name"], s["stress_MPa"]))


if __name__ == "__main__":
    main()
