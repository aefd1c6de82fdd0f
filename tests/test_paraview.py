#!/usr/bin/env python3
"""The XDMF sidecars opened by ParaView itself.

Run by ctest with Debian's python3 (the driver): it makes a small run with granular-sim, then
hands every XDMF file of that run and of the golden runs (tests/data/format-*/run) to
ParaView's pvbatch, under xvfb-run when there is no display. Inside pvbatch (the check), each
file is read with ParaView's XDMF reader and compared with what the file declares: the grids,
the number of grains and contacts, every array with its centring, components and length, and
the values of the radii against the HDF5 file. It then renders the force chains of the last
checkpoint's peak into a PNG and checks the image is not blank.

Exit code 77 (ctest's SKIP_RETURN_CODE) with a message when ParaView is not installed:
scripts/setup --viz installs it.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SKIP = 77


def declared(xmf):
    """What the XDMF file says: grid name -> (cells, points, {array: (centre, components, length)})."""
    grids = {}
    for grid in ET.parse(xmf).getroot().iter("Grid"):
        topo = grid.find("Topology")
        geo_items = grid.find("Geometry").findall("DataItem")
        points = int(geo_items[0].get("Dimensions").split()[0])
        arrays = {}
        for a in grid.findall("Attribute"):
            dims = [int(d) for d in a.find("DataItem").get("Dimensions").split()]
            components = {"Scalar": 1, "Vector": 3}[a.get("AttributeType", "Scalar")]
            arrays[a.get("Name")] = (a.get("Center"), components, dims[0])
        time = grid.find("Time")
        grids[grid.get("Name")] = (int(topo.get("NumberOfElements")), points, arrays,
                                   float(time.get("Value")) if time is not None else None)
    return grids


def check(files, png):
    """Inside pvbatch: every file read by ParaView's XDMF reader matches its declaration."""
    import h5py
    import numpy as np
    from paraview import servermanager
    from paraview.simple import ColorBy, CreateView, Render, ResetCamera, SaveScreenshot, Show, XDMFReader
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    failures = []
    last = None
    for f in files:
        want = declared(f)
        reader = XDMFReader(FileNames=[f])
        reader.GridStatus = list(want)
        reader.UpdatePipeline()
        data = servermanager.Fetch(reader)
        got = {}
        for i in range(data.GetNumberOfBlocks()):
            got[data.GetMetaData(i).Get(vtk.vtkCompositeDataSet.NAME())] = data.GetBlock(i)
        if sorted(got) != sorted(want):
            failures.append(f"{f}: ParaView reads grids {sorted(got)}, the file declares {sorted(want)}")
            continue
        for name, (cells, points, arrays, time) in want.items():
            block = got[name]
            if block.GetNumberOfCells() != cells or block.GetNumberOfPoints() != points:
                failures.append(f"{f}: {name}: {block.GetNumberOfCells()} cells and {block.GetNumberOfPoints()} "
                                f"points, the file declares {cells} and {points}")
            for array, (centre, components, length) in arrays.items():
                field = block.GetPointData() if centre == "Node" else block.GetCellData()
                a = field.GetArray(array)
                if a is None:
                    failures.append(f"{f}: {name}: array {array} ({centre}) is missing in ParaView")
                    continue
                if a.GetNumberOfComponents() != components or a.GetNumberOfTuples() != length:
                    failures.append(f"{f}: {name}: {array} has {a.GetNumberOfComponents()} components x "
                                    f"{a.GetNumberOfTuples()}, the file declares {components} x {length}")
        if time is not None and list(reader.TimestepValues or [time]) != [time]:
            failures.append(f"{f}: time steps {reader.TimestepValues}, the file declares {time}")
        # The values reach ParaView unchanged: the radii against the checkpoint itself.
        grains = got["state/grains"]
        h5 = os.path.join(os.path.dirname(f), os.path.basename(f)[:-4] + ".h5")
        with h5py.File(h5, "r") as c:
            if not np.array_equal(vtk_to_numpy(grains.GetPointData().GetArray("radius")), c["state/grains/radius"][()]):
                failures.append(f"{f}: radii in ParaView differ from {h5}")
        print(f"{f}: {', '.join(f'{n} {got[n].GetNumberOfCells()} cells' for n in sorted(got))}: ok")
        if "peak/contacts" in want:
            last = f

    if last is None:
        failures.append("no checkpoint with a peak among the files: nothing to render")
    else:
        view = CreateView("RenderView")
        view.ViewSize = [900, 450]
        view.OrientationAxesVisibility = 0
        chains = XDMFReader(FileNames=[last])
        chains.GridStatus = ["peak/contacts"]
        display = Show(chains, view)
        ColorBy(display, ("CELLS", "normal_force"))
        display.LineWidth = 2.0
        ResetCamera(view)
        Render(view)
        SaveScreenshot(png, view, ImageResolution=[900, 450])
        image = vtk.vtkPNGReader()
        image.SetFileName(png)
        image.Update()
        pixels = vtk_to_numpy(image.GetOutput().GetPointData().GetScalars())
        if pixels.size == 0 or (pixels.min(axis=0) == pixels.max(axis=0)).all():
            failures.append(f"{png}: the force-chain image is blank")
        else:
            print(f"{png}: force chains rendered, {len(np.unique(pixels, axis=0))} colours")
    for line in failures:
        print("FAIL:", line)
    return 1 if failures else 0


def drive(sim, png_out):
    pvbatch = shutil.which("pvbatch") or shutil.which("pvpython")
    if not pvbatch:
        print("SKIP: ParaView is not installed (no pvbatch or pvpython on PATH); scripts/setup --viz installs "
              "Debian's paraview, python3-paraview and xvfb")
        return SKIP
    prefix = []
    if not os.environ.get("DISPLAY"):
        xvfb = shutil.which("xvfb-run")
        if not xvfb:
            print("SKIP: no display and no xvfb-run to render offscreen; scripts/setup --viz installs xvfb")
            return SKIP
        prefix = [xvfb, "-a"]
    with tempfile.TemporaryDirectory(prefix="gs-paraview-") as tmp:
        run = os.path.join(tmp, "run")
        subprocess.run([sim, "run", os.path.join(ROOT, "tests", "data", "golden.toml"), "--out", run,
                        "--max-cycles", "2"], check=True, stdout=subprocess.DEVNULL)
        files = []
        for d in [run] + sorted(os.path.join(ROOT, "tests", "data", v, "run")
                                for v in os.listdir(os.path.join(ROOT, "tests", "data")) if v.startswith("format-")):
            cdir = os.path.join(d, "checkpoints")
            files += [os.path.join(cdir, n) for n in sorted(os.listdir(cdir)) if n.endswith(".xmf")]
        png = png_out or os.path.join(tmp, "force_chains.png")
        done = subprocess.run(prefix + [pvbatch, os.path.abspath(__file__), "--check", png] + files)
        return done.returncode


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sim", help="the granular-sim binary (driver mode)")
    p.add_argument("--png", help="where to keep the rendered force chains (default: a temporary file)")
    p.add_argument("--check", metavar="PNG", help="inside pvbatch: check FILES and render into PNG")
    p.add_argument("files", nargs="*")
    a = p.parse_args()
    if a.check:
        code = check(a.files, a.check)
        # pvbatch's teardown under Xvfb fails with GLXBadContext after the work is done; the
        # verdict is the checks', so leave without it.
        sys.stdout.flush()
        os._exit(code)
    if not a.sim:
        p.error("--sim is required")
    return drive(a.sim, a.png)


if __name__ == "__main__":
    sys.exit(main())
