#!/usr/bin/env python3
"""The XDMF and VTK files opened by ParaView itself.

Run by ctest with Debian's python3 (the driver): it makes a small run with granular-sim, with
frames inside its cycles (output.frames_per_branch), then hands every XDMF file of that run and
of the golden runs (tests/data/format-*/run), and the run's frames and VTK files, to
ParaView's pvbatch, under xvfb-run when there is no display. Inside pvbatch (the check):

- each checkpoint's XMF is read with ParaView's XDMF reader and compared with what the file
  declares: the grids, the number of grains and contacts, every array with its centring,
  components and length, and the values of the radii against the HDF5 file;
- each checkpoint's .pvd (its VTK sidecar) is read with the PVD reader: its parts, their grains
  and contacts against the checkpoint, velocity and force as 3-component vectors;
- each frames XMF (RUN/frames/cycle-NNNN.xmf) is read with the XDMF, Xdmf3ReaderS and
  Xdmf3ReaderT readers, and each frames .pvd with the PVD reader: the time steps are the frames'
  times, and at every one of them the grains (count, positions and radii against the frames
  file, velocity and force with 3 components), the contact segments and the walls are checked;
- the force chains of the last checkpoint's peak, and of the peak frame, are rendered into PNGs
  that must not be blank.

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


def leaves(data):
    """The datasets of a (possibly nested) composite, in order, each with its block name or None."""
    import vtk
    out = []

    def walk(d, name):
        if d is None:
            return
        if d.IsA("vtkMultiBlockDataSet"):
            for i in range(d.GetNumberOfBlocks()):
                md = d.GetMetaData(i) if d.HasMetaData(i) else None
                walk(d.GetBlock(i), md.Get(vtk.vtkCompositeDataSet.NAME()) if md and md.Has(vtk.vtkCompositeDataSet.NAME()) else name)
        elif d.IsA("vtkMultiPieceDataSet"):
            for i in range(d.GetNumberOfPieces()):
                walk(d.GetPiece(i), name)
        else:
            out.append((name.split("[")[0] if name else None, d))

    walk(data, None)
    return out


def declared_frames(xmf):
    """A frames XMF's temporal collection: [(time, [(grid, cells, points, {array: (centre, components)})])]."""
    frames = []
    temporal = ET.parse(xmf).getroot().find("Domain").find("Grid")
    for frame in temporal.findall("Grid"):
        grids = []
        for grid in frame.findall("Grid"):
            points = int(grid.find("Geometry").find("DataItem").get("Dimensions").split()[0])
            arrays = {a.get("Name"): (a.get("Center"), {"Scalar": 1, "Vector": 3}[a.get("AttributeType")])
                      for a in grid.findall("Attribute")}
            grids.append((grid.get("Name"), int(grid.find("Topology").get("NumberOfElements")), points, arrays))
        frames.append((float(frame.find("Time").get("Value")), grids))
    return frames


def check_frames(xmfs, failures):
    """The frames files of a run in the XDMF readers (Xdmf2 and both Xdmf3) and in the PVD reader."""
    import h5py
    import numpy as np
    from paraview import servermanager
    from paraview.simple import Delete, PVDReader, Xdmf3ReaderS, Xdmf3ReaderT, XDMFReader
    from vtk.util.numpy_support import vtk_to_numpy

    vector_arrays = {"grains": ["velocity", "force"]}
    for xmf in xmfs:
        want = declared_frames(xmf)
        h5 = xmf[:-4] + ".h5"
        with h5py.File(h5, "r") as f:
            times = list(f["index/time"][()])
            grains = len(f["grain_vertices"])
            truth = [(f[f"frames/{k:04d}/grains/position"][()], f[f"frames/{k:04d}/grains/radius"][()],
                      int(f["index/segments"][k])) for k in range(len(times))]
        if [t for t, _ in want] != times:
            failures.append(f"{xmf}: the XMF's times differ from {h5}'s /index/time")
        # The Xdmf3 readers resolve the HDF5 file against the XMF's directory only from an
        # absolute path.
        readers = {"XDMF Reader": lambda: XDMFReader(FileNames=[xmf]),
                   "Xdmf3ReaderS": lambda: Xdmf3ReaderS(FileName=[xmf]),
                   "Xdmf3ReaderT": lambda: Xdmf3ReaderT(FileName=[xmf]),
                   "PVD Reader": lambda: PVDReader(FileName=xmf[:-4] + ".pvd")}
        for label, make in readers.items():
            reader = make()
            steps = list(reader.TimestepValues or [])
            if steps != times:
                failures.append(f"{xmf}: {label} gives {len(steps)} time steps, the file has {len(times)} frames")
                Delete(reader)
                continue
            bad = len(failures)
            for k, t in enumerate(steps):
                reader.UpdatePipeline(t)
                blocks = leaves(servermanager.Fetch(reader))
                names = [g for g, _, _, _ in want[k][1]]
                if len(blocks) != len(names):
                    failures.append(f"{xmf}: {label}, frame {k}: {len(blocks)} blocks, the file declares {names}")
                    continue
                for (name, data), (grid, cells, points, arrays) in zip(blocks, want[k][1]):
                    if name not in (None, grid):
                        failures.append(f"{xmf}: {label}, frame {k}: block {name} where {grid} is declared")
                    if data.GetNumberOfCells() != cells or data.GetNumberOfPoints() != points:
                        failures.append(f"{xmf}: {label}, frame {k}: {grid} has {data.GetNumberOfCells()} cells and "
                                        f"{data.GetNumberOfPoints()} points, the file declares {cells} and {points}")
                    for array, (centre, components) in arrays.items():
                        a = (data.GetPointData() if centre == "Node" else data.GetCellData()).GetArray(array)
                        if a is None or a.GetNumberOfComponents() != components:
                            failures.append(f"{xmf}: {label}, frame {k}: {grid} array {array} is missing or has "
                                            f"{a.GetNumberOfComponents() if a else 0} components, not {components}")
                    for array in vector_arrays.get(grid, []):
                        a = data.GetPointData().GetArray(array)
                        if a is None or a.GetNumberOfComponents() != 3:
                            failures.append(f"{xmf}: {label}, frame {k}: {grid} has no 3-component {array}")
                    if grid == "grains":
                        position, radius, _ = truth[k]
                        if data.GetNumberOfPoints() != grains:
                            failures.append(f"{xmf}: {label}, frame {k}: {data.GetNumberOfPoints()} grains, not {grains}")
                        elif not (np.array_equal(vtk_to_numpy(data.GetPoints().GetData()), position) and
                                  np.array_equal(vtk_to_numpy(data.GetPointData().GetArray("radius")), radius)):
                            failures.append(f"{xmf}: {label}, frame {k}: positions or radii differ from {h5}")
                    if grid == "contacts" and data.GetNumberOfCells() != truth[k][2]:
                        failures.append(f"{xmf}: {label}, frame {k}: {data.GetNumberOfCells()} contact segments, "
                                        f"{h5} has {truth[k][2]}")
            if len(failures) == bad:
                print(f"{xmf}: {label}: {len(steps)} time steps, {grains} grains, "
                      f"{min(n for _, _, n in truth)}..{max(n for _, _, n in truth)} contact segments per frame: ok")
            Delete(reader)


def check_checkpoint_vtk(pvds, failures):
    """Each checkpoint's VTK sidecar in the PVD reader, against the checkpoint."""
    import h5py
    import numpy as np
    from paraview import servermanager
    from paraview.simple import Delete, PVDReader
    from vtk.util.numpy_support import vtk_to_numpy

    for pvd in pvds:
        reader = PVDReader(FileName=pvd)
        reader.UpdatePipeline()
        blocks = dict(leaves(servermanager.Fetch(reader)))
        with h5py.File(pvd[:-4] + ".h5", "r") as c:
            parts = {"grains": "state/grains", "contacts": "state/contacts"}
            if "peak" in c:
                parts.update({"peak-grains": "peak/grains", "peak-contacts": "peak/contacts"})
            if sorted(blocks) != sorted(parts):
                failures.append(f"{pvd}: parts {sorted(blocks)}, expected {sorted(parts)}")
                continue
            for part, group in parts.items():
                data, rows = blocks[part], len(c[group + "/i" if "contacts" in part else group + "/x"])
                if "grains" in part:
                    if data.GetNumberOfPoints() != rows or not np.array_equal(
                            vtk_to_numpy(data.GetPointData().GetArray("radius")), c[group + "/radius"][()]):
                        failures.append(f"{pvd}: {part}: {data.GetNumberOfPoints()} grains or radii differ from the checkpoint's {rows}")
                    if part == "grains" and any(data.GetPointData().GetArray(v) is None or
                                                data.GetPointData().GetArray(v).GetNumberOfComponents() != 3
                                                for v in ("velocity", "force")):
                        failures.append(f"{pvd}: {part}: velocity and force are not 3-component vectors")
                elif not rows <= data.GetNumberOfCells() <= 2 * rows:
                    failures.append(f"{pvd}: {part}: {data.GetNumberOfCells()} segments for {rows} contacts")
        print(f"{pvd}: {', '.join(f'{p} {blocks[p].GetNumberOfCells()} cells' for p in sorted(blocks))}: ok")
        Delete(reader)


def render_chains(source, png, failures, what, time=None):
    """The contact segments of `source` (at `time`), coloured by normal force, into PNG; fails if blank."""
    import numpy as np
    from paraview.simple import ColorBy, CreateView, Delete, Render, ResetCamera, SaveScreenshot, Show
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    view = CreateView("RenderView")
    view.ViewSize = [900, 450]
    view.OrientationAxesVisibility = 0
    if time is not None:
        view.ViewTime = time
    display = Show(source, view)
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
        failures.append(f"{png}: the force-chain image of {what} is blank")
    else:
        print(f"{png}: force chains of {what} rendered, {len(np.unique(pixels, axis=0))} colours")
    Delete(view)


def check(files, png):
    """Inside pvbatch: every file read by ParaView's XDMF reader matches its declaration."""
    import h5py
    import numpy as np
    from paraview import servermanager
    from paraview.simple import ColorBy, CreateView, Render, ResetCamera, SaveScreenshot, Show, XDMFReader
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    frames = [f for f in files if f.endswith(".xmf") and os.path.basename(os.path.dirname(f)) == "frames"]
    pvds = [f for f in files if f.endswith(".pvd") and os.path.basename(os.path.dirname(f)) == "checkpoints"]
    files = [f for f in files if f not in frames and f not in pvds]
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
        chains = XDMFReader(FileNames=[last])
        chains.GridStatus = ["peak/contacts"]
        render_chains(chains, png, failures, f"{last}'s peak")

    check_checkpoint_vtk(pvds, failures)
    check_frames(frames, failures)
    if not frames:
        failures.append("no frames files among the files")
    else:
        # The peak frame (loading's last) of the last cycle, its contacts alone.
        from paraview.simple import ExtractBlock, PVDReader
        pvd = PVDReader(FileName=frames[-1][:-4] + ".pvd")
        steps = list(pvd.TimestepValues)
        peak = steps[len(steps) // 2 - 1]
        contacts = ExtractBlock(Input=pvd)
        contacts.Selectors = ["/Root/contacts"]
        render_chains(contacts, os.path.join(os.path.dirname(png), "paraview-frames-force-chains.png"), failures,
                      f"the peak frame of {frames[-1]}", time=peak)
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
        # The golden configuration with frames: 5 per branch, 10 per cycle.
        config = os.path.join(tmp, "frames.toml")
        with open(os.path.join(ROOT, "tests", "data", "golden.toml")) as golden, open(config, "w") as out:
            out.write(golden.read() + "[output]\nframes_per_branch = 5\n")
        subprocess.run([sim, "run", config, "--out", run, "--max-cycles", "2"], check=True, stdout=subprocess.DEVNULL)
        files = []
        for d in [run] + sorted(os.path.join(ROOT, "tests", "data", v, "run")
                                for v in os.listdir(os.path.join(ROOT, "tests", "data")) if v.startswith("format-")):
            cdir = os.path.join(d, "checkpoints")
            files += [os.path.join(cdir, n) for n in sorted(os.listdir(cdir)) if n.endswith(".xmf")]
        cdir = os.path.join(run, "checkpoints")
        files += [os.path.join(cdir, n) for n in sorted(os.listdir(cdir)) if n.endswith(".pvd")]
        fdir = os.path.join(run, "frames")
        files += [os.path.join(fdir, n) for n in sorted(os.listdir(fdir)) if n.endswith(".xmf")]
        png = png_out or os.path.join(tmp, "force_chains.png")
        # An abort (SIGABRT: 134 from xvfb-run's shell, -6 without it) where pvbatch opens its
        # render window means an X server that is not up yet on a loaded machine: tried again,
        # twice. A reader that crashes on a file crashes every time and still fails the test.
        for attempt in range(3):
            done = subprocess.run(prefix + [pvbatch, os.path.abspath(__file__), "--check", png] + files)
            if done.returncode not in (134, -6):
                break
            print(f"pvbatch aborted (exit {done.returncode}), attempt {attempt + 1} of 3", flush=True)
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
