#!/usr/bin/env python3
"""Screenshot check of granpen's VTK files: VTK renders offscreen one slip-line field (a
30-degree cone, the net coloured by the major compression sigma_3) and one DEM frame of a
short penetration (particles as spheres coloured by speed, the cone surface), 800 x 600 PNGs,
and checks each picture is a real image (not blank: enough coloured pixels and colours).

  bench/vtk_screenshots.py GRANPEN_EXE [--out DIR] [--work DIR]

Writes DIR/slipline_field.png and DIR/dem_frame.png (default docs/img, the pictures of
docs/vtk-output.md). Needs python3-vtk9; without a display it runs itself under xvfb-run
(Debian xvfb), and exits 77 (skipped) when neither is there.
"""
import argparse
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SIZE = (800, 600)
MIN_INK_FRACTION = 0.05  # of the pixels not background
MIN_COLOURS = 30

TINY_CASE = ('name = "tiny"\nmaterial = "spherical"\n[particles]\ndiameter_scale = 1.5\n'
             '[box]\nwidth_x = "24 mm"\nlayer_height = "10 mm"\nheight = "40 mm"\n[pack]\nseed = 11\n'
             '[cone]\nhalf_angle = "30 deg"\nradius = "5 mm"\nspeed = "200 mm/s"\nstop_depth = "3 mm"\n'
             'gap = "2 mm"\nrelax_time = "0.002 s"\n[run]\nrayleigh_fraction = 0.3\n'
             'force_interval = "0.1 mm"\nvtk_interval = "0.005 s"\n')


def run(cmd, cwd):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("%s failed (%d): %s%s" % (" ".join(cmd), r.returncode, r.stdout, r.stderr))


def reader(path):
    import vtk
    r = {".vtu": vtk.vtkXMLUnstructuredGridReader, ".vtp": vtk.vtkXMLPolyDataReader}[os.path.splitext(path)[1]]()
    r.SetFileName(path)
    r.Update()
    return r


def window():
    import vtk
    ren = vtk.vtkRenderer()
    ren.SetBackground(1.0, 1.0, 1.0)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(*SIZE)
    win.AddRenderer(ren)
    return ren, win


def scalar_bar(ren, lut, title):
    import vtk
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle(title)
    bar.SetNumberOfLabels(5)
    bar.SetMaximumWidthInPixels(90)
    for p in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        p.SetColor(0.1, 0.1, 0.1)
        p.SetFontSize(14)
    ren.AddActor2D(bar)


def save(win, path):
    import vtk
    win.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.Update()
    w = vtk.vtkPNGWriter()
    w.SetFileName(path)
    w.SetInputConnection(grab.GetOutputPort())
    w.Write()


def check_png(path):
    """Not blank: a share of non-white pixels and many colours."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    dims = img.GetDimensions()
    px = vtk_to_numpy(img.GetPointData().GetScalars())[:, :3]
    ink = (px < 245).any(axis=1).mean()
    colours = len({tuple(p) for p in px[::7]})
    ok = dims[:2] == SIZE and ink >= MIN_INK_FRACTION and colours >= MIN_COLOURS
    print("%s: %dx%d, %.0f %% ink, %d colours: %s" % (path, dims[0], dims[1], 100 * ink, colours,
                                                       "ok" if ok else "FAILED"))
    return ok


def slipline_picture(exe, work, out):
    import vtk
    run([exe, "field", "--geometry", "cone", "--phi", "30deg", "--half-angle", "60deg", "--surcharge", "1kPa",
         "--radius", "14.3mm", "--n", "30", "--out-vtu", "net.vtu"], work)
    grid = reader(os.path.join(work, "net.vtu")).GetOutput()
    grid.GetPointData().SetActiveScalars("principal_stress_Pa")
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.667, 0.0)
    lut.SetVectorModeToComponent()
    lut.SetVectorComponent(2)
    # the colour range of the bulk (5th-95th percentile): the tip's stress concentration would
    # take the whole scale
    from vtk.util.numpy_support import vtk_to_numpy
    s3 = sorted(vtk_to_numpy(grid.GetPointData().GetArray("principal_stress_Pa"))[:, 2])
    lut.SetRange(s3[len(s3) // 20], s3[len(s3) * 19 // 20])
    lut.Build()
    mapper = vtk.vtkDataSetMapper()
    mapper.SetInputData(grid)
    mapper.SetLookupTable(lut)
    mapper.SetScalarModeToUsePointFieldData()
    mapper.SelectColorArray("principal_stress_Pa")
    mapper.SetColorModeToMapScalars()
    mapper.UseLookupTableScalarRangeOn()
    ren, win = window()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    ren.AddActor(actor)
    edges = vtk.vtkActor()
    em = vtk.vtkDataSetMapper()
    em.SetInputData(grid)
    em.ScalarVisibilityOff()
    edges.SetMapper(em)
    edges.GetProperty().SetRepresentationToWireframe()
    edges.GetProperty().SetColor(0.2, 0.2, 0.2)
    edges.GetProperty().SetOpacity(0.25)
    ren.AddActor(edges)
    scalar_bar(ren, lut, "sigma_3 [Pa]")
    ren.ResetCamera()
    ren.GetActiveCamera().Zoom(1.2)
    path = os.path.join(out, "slipline_field.png")
    save(win, path)
    return check_png(path)


def dem_picture(exe, work, out):
    import vtk
    case = os.path.join(work, "tiny.toml")
    with open(case, "w") as f:
        f.write(TINY_CASE)
    layer = os.path.join(ROOT, "tests/regression/data/tiny_layer.dump")
    run([exe, "dem", "penetrate", case, "--layer", layer, "-o", "pen", "--threads", "2", "--quiet"], work)
    frames = sorted((f for f in os.listdir(os.path.join(work, "pen")) if f.startswith("cone_")),
                    key=lambda f: int(f[5:-4]))
    step = frames[-1][5:-4]
    particles = reader(os.path.join(work, "pen", "particles_%s.vtp" % step)).GetOutput()
    speed = vtk.vtkArrayCalculator()
    speed.SetInputData(particles)
    speed.AddVectorArrayName("velocity_m_s")
    speed.SetFunction("mag(velocity_m_s)")
    speed.SetResultArrayName("speed")
    speed.Update()
    data = speed.GetOutput()
    # cut away the half z > 0 to show the cone inside the layer
    keep = vtk.vtkPolyData()
    pts, ids = vtk.vtkPoints(), []
    for i in range(data.GetNumberOfPoints()):
        if data.GetPoint(i)[2] < 0.0:
            ids.append(i)
            pts.InsertNextPoint(data.GetPoint(i))
    keep.SetPoints(pts)
    for name in ("radius_m", "speed"):
        src = data.GetPointData().GetArray(name)
        a = vtk.vtkDoubleArray()
        a.SetName(name)
        for i in ids:
            a.InsertNextValue(src.GetValue(i))
        keep.GetPointData().AddArray(a)
    keep.GetPointData().SetActiveScalars("radius_m")
    sphere = vtk.vtkSphereSource()
    sphere.SetRadius(1.0)
    sphere.SetThetaResolution(12)
    sphere.SetPhiResolution(8)
    glyph = vtk.vtkGlyph3D()
    glyph.SetInputData(keep)
    glyph.SetSourceConnection(sphere.GetOutputPort())
    glyph.SetScaleModeToScaleByScalar()
    glyph.SetScaleFactor(1.0)
    glyph.SetColorModeToColorByScalar()
    glyph.SetInputArrayToProcess(0, 0, 0, 0, "radius_m")
    glyph.SetInputArrayToProcess(3, 0, 0, 0, "speed")
    glyph.Update()
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.667, 0.0)
    lut.SetRange(0.0, 0.2)
    lut.Build()
    gm = vtk.vtkPolyDataMapper()
    gm.SetInputConnection(glyph.GetOutputPort())
    gm.SetLookupTable(lut)
    gm.SetScalarModeToUsePointFieldData()
    gm.SelectColorArray("speed")
    gm.UseLookupTableScalarRangeOn()
    ren, win = window()
    ga = vtk.vtkActor()
    ga.SetMapper(gm)
    ren.AddActor(ga)
    cone = reader(os.path.join(work, "pen", "cone_%s.vtp" % step))
    cm = vtk.vtkPolyDataMapper()
    cm.SetInputConnection(cone.GetOutputPort())
    ca = vtk.vtkActor()
    ca.SetMapper(cm)
    ca.GetProperty().SetColor(0.6, 0.6, 0.65)
    ren.AddActor(ca)
    scalar_bar(ren, lut, "speed [m/s]")
    cam = ren.GetActiveCamera()
    cam.SetFocalPoint(0.0, -0.004, 0.0)
    cam.SetPosition(0.02, 0.012, 0.06)
    cam.SetViewUp(0.0, 1.0, 0.0)
    ren.ResetCamera()
    cam.Zoom(1.3)
    path = os.path.join(out, "dem_frame.png")
    save(win, path)
    return check_png(path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("granpen")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "img"))
    ap.add_argument("--work", default=os.path.join(os.environ.get("TMPDIR", "/tmp"), "granpen_vtk_screenshots"))
    a = ap.parse_args()
    if not os.environ.get("DISPLAY") and not os.environ.get("GRANPEN_UNDER_XVFB"):
        if not shutil.which("xvfb-run"):
            print("no display and no xvfb-run (Debian xvfb): skipped")
            return 77
        env = dict(os.environ, GRANPEN_UNDER_XVFB="1")
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24", sys.executable] + sys.argv
        return subprocess.run(cmd, env=env).returncode
    try:
        import vtk  # noqa: F401
    except ImportError:
        print("python3-vtk9 not installed: skipped")
        return 77
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    os.makedirs(a.out, exist_ok=True)
    exe = os.path.abspath(a.granpen)
    ok = slipline_picture(exe, a.work, a.out)
    ok = dem_picture(exe, a.work, a.out) and ok
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
