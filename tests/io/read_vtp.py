#!/usr/bin/python3
"""Read rheodem's .vtp/.pvd files with VTK's own XML reader and check them against expected.json.

Usage: /usr/bin/python3 tests/io/read_vtp.py DIR/expected.json

The files and expected.json are written by test_io's case "vtp: files for the VTK reader test"
(ctest io_vtk_reader_files). Needs VTK's Python bindings (Debian: python3-vtk9) and NumPy
(python3-numpy); without them the test fails, it never skips. The .pvd is read as ParaView's PVD
reader does: its DataSet entries' files, relative to the .pvd's folder, each read as PolyData.
"""
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError as e:  # pragma: no cover - the message is the point
    sys.exit(f"FAIL: VTK's Python bindings are missing ({e}); install python3-vtk9 and python3-numpy "
             f"(run with /usr/bin/python3)")

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


class _Errors(object):
    """Collects VTK error/warning output (a reader that complains has failed)."""

    def __init__(self):
        self.out = vtk.vtkStringOutputWindow()
        vtk.vtkOutputWindow.SetInstance(self.out)

    def text(self):
        return self.out.GetOutput()


def read_polydata(path, errors):
    if not os.path.isfile(path):
        failures.append(f"{path}: missing")
        return None
    before = errors.text()
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    check(r.GetErrorCode() == 0, f"{path}: reader error code {r.GetErrorCode()}")
    new = errors.text()[len(before):]
    check("ERROR" not in new and "Warning" not in new, f"{path}: VTK reported: {new.strip()}")
    return r.GetOutput()


def array(data, name, kind):
    a = (data.GetPointData() if kind == "point" else data.GetCellData()).GetArray(name)
    if a is None:
        failures.append(f"no {kind} array '{name}'")
        return None
    return vtk_to_numpy(a)


def field(data, name):
    a = data.GetFieldData().GetArray(name)
    return None if a is None else a.GetTuple1(0)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        exp = json.load(f)
    root = os.path.dirname(os.path.abspath(sys.argv[1]))
    errors = _Errors()
    radius_of = {}
    print(f"VTK {vtk.vtkVersion.GetVTKVersion()}")

    # --- particles ---
    pe = exp["particles"]
    d = read_polydata(os.path.join(root, pe["file"]), errors)
    if d is not None:
        n = pe["n"]
        check(d.GetNumberOfPoints() == n, f"particles: {d.GetNumberOfPoints()} points, expected {n}")
        check(d.GetNumberOfVerts() == n, f"particles: {d.GetNumberOfVerts()} vertices, expected {n}")
        check(d.GetNumberOfCells() == n, f"particles: {d.GetNumberOfCells()} cells, expected {n}")
        check(field(d, "TimeValue") == pe["time"], "particles: TimeValue")
        check(field(d, "step") == pe["step"], "particles: step")
        pts = vtk_to_numpy(d.GetPoints().GetData())
        arrays = {name: array(d, name, "point")
                  for name in ("id", "radius", "mass", "velocity", "lab_velocity", "omega", "contacts",
                               "enduring_fraction")}
        for name, a in arrays.items():
            if a is not None:
                check(a.shape[0] == n, f"particles: '{name}' has {a.shape[0]} tuples")
        check(d.GetPointData().GetArray("id").GetDataTypeAsString() == "unsigned int", "particles: id is UInt32")
        # a vertex cell per particle, vertex i = point i
        cell_ok = all(d.GetCell(i).GetCellType() == vtk.VTK_VERTEX and d.GetCell(i).GetPointId(0) == i
                      for i in range(n))
        check(cell_ok, "particles: vertex i is not point i")
        for c in pe["check"]:
            i = c["index"]
            check(list(pts[i]) == c["position"], f"particles[{i}]: position {list(pts[i])} != {c['position']}")
            check(arrays["id"][i] == c["id"], f"particles[{i}]: id")
            check(arrays["radius"][i] == c["radius"], f"particles[{i}]: radius")
            check(list(arrays["velocity"][i]) == c["velocity"], f"particles[{i}]: velocity")
            check(list(arrays["omega"][i]) == c["omega"], f"particles[{i}]: omega")
            check(arrays["contacts"][i] == c["contacts"], f"particles[{i}]: contacts")
            check(arrays["enduring_fraction"][i] == c["enduring_fraction"], f"particles[{i}]: enduring_fraction")
        radius_of.update({int(a): float(b) for a, b in zip(arrays["id"], arrays["radius"])})
        ef = arrays["enduring_fraction"]
        check(math.isclose(float(ef.sum()), pe["sum_enduring_fraction"], rel_tol=1e-12, abs_tol=1e-12),
              "particles: sum of enduring_fraction")
        check(bool(((ef >= 0) & (ef <= 1)).all()), "particles: enduring_fraction outside [0, 1]")
        print(f"particles.vtp: {d.GetNumberOfPoints()} points, {d.GetNumberOfVerts()} vertices, "
              f"arrays {[d.GetPointData().GetArrayName(k) for k in range(d.GetPointData().GetNumberOfArrays())]}, "
              f"mean enduring fraction {float(ef.mean()):.4f}")

    # --- contacts ---
    ce = exp["contacts"]
    d = read_polydata(os.path.join(root, ce["file"]), errors)
    if d is not None:
        nc = ce["n"]
        check(d.GetNumberOfLines() == nc, f"contacts: {d.GetNumberOfLines()} lines, expected {nc}")
        check(d.GetNumberOfPoints() == 2 * nc, f"contacts: {d.GetNumberOfPoints()} points, expected {2 * nc}")
        pts = vtk_to_numpy(d.GetPoints().GetData())
        fn, ft = array(d, "normal_force", "cell"), array(d, "tangential_force", "cell")
        mag, ov = array(d, "normal_force_magnitude", "cell"), array(d, "overlap", "cell")
        age, stuck, end = array(d, "age", "cell"), array(d, "stuck", "cell"), array(d, "enduring", "cell")
        ids = (array(d, "id_i", "cell"), array(d, "id_j", "cell"))
        check(d.GetCellData().GetArray("stuck").GetDataTypeAsString() == "unsigned char", "contacts: stuck is UInt8")
        for c in range(nc):
            cell = d.GetCell(c)
            if cell.GetCellType() != vtk.VTK_LINE or cell.GetPointId(0) != 2 * c or cell.GetPointId(1) != 2 * c + 1:
                failures.append(f"contacts: cell {c} is not the line (2c, 2c+1)")
                break
        length = ((pts[0::2] - pts[1::2]) ** 2).sum(axis=1) ** 0.5
        # short lines through periodic boundaries: |x_i - x_j'| = a_i + a_j - delta, not ~ the box
        check(bool((length < ce["box_length"] / 4).all()), f"contacts: a line of length {float(length.max())} (across the box?)")
        if radius_of:
            rsum = [radius_of[int(a)] + radius_of[int(b)] for a, b in zip(ids[0], ids[1])]
            check(all(abs(l + o - s) < 1e-9 for l, o, s in zip(length, ov, rsum)),
                  "contacts: line length + overlap != a_i + a_j")
        check(bool((abs(((fn ** 2).sum(axis=1)) ** 0.5 - mag) <= 1e-12 * (1 + mag)).all()), "contacts: |F_n|")
        check(bool((ov > 0).all()), "contacts: a non-positive overlap")
        check(int(end.sum()) == ce["enduring"], f"contacts: {int(end.sum())} enduring, expected {ce['enduring']}")
        check(bool((end <= stuck).all()), "contacts: enduring but not stuck")
        check(bool((ids[0] != ids[1]).all()), "contacts: a self-contact")
        for e in ce["check"]:
            c = e["index"]
            check(list(fn[c]) == e["normal_force"], f"contacts[{c}]: normal force {list(fn[c])} != {e['normal_force']}")
            check(list(ft[c]) == e["tangential_force"], f"contacts[{c}]: tangential force")
            check(age[c] == e["age"], f"contacts[{c}]: age")
            r = list(pts[2 * c] - pts[2 * c + 1])
            check(all(math.isclose(a, b, abs_tol=1e-12) for a, b in zip(r, e["r"])), f"contacts[{c}]: x_i - x_j' != r")
        print(f"contacts.vtp: {d.GetNumberOfLines()} lines, {d.GetNumberOfPoints()} points, "
              f"{int(end.sum())} enduring, {int(stuck.sum())} stuck, max |F_n| {float(mag.max()):.6g}, "
              f"line length {float(length.min()):.4f}..{float(length.max()):.4f}")

    # --- series (.pvd) ---
    se = exp["series"]
    pvd = os.path.join(root, se["file"])
    try:
        tree = ET.parse(pvd)
    except (OSError, ET.ParseError) as e:
        failures.append(f"{pvd}: {e}")
        tree = None
    if tree is not None:
        top = tree.getroot()
        check(top.tag == "VTKFile" and top.get("type") == "Collection", "pvd: not a VTKFile Collection")
        sets = top.findall("./Collection/DataSet")
        check(len(sets) == len(se["frames"]), f"pvd: {len(sets)} entries, expected {len(se['frames'])}")
        for ds, fr in zip(sets, se["frames"]):
            check(float(ds.get("timestep")) == fr["time"], f"pvd: timestep {ds.get('timestep')} != {fr['time']}")
            check(ds.get("file") == fr["file"], f"pvd: file {ds.get('file')} != {fr['file']}")
            check(not os.path.isabs(ds.get("file")), "pvd: absolute file path")
            fd = read_polydata(os.path.join(os.path.dirname(pvd), ds.get("file")), errors)
            if fd is not None:
                check(fd.GetNumberOfPoints() == fr["n"], f"pvd: {ds.get('file')} has {fd.GetNumberOfPoints()} points")
                check(field(fd, "TimeValue") == fr["time"], f"pvd: {ds.get('file')} TimeValue")
        print(f"series.pvd: {len(sets)} datasets at t = {[float(s.get('timestep')) for s in sets]}")

    # --- parallel file (.pvtp), read as ParaView does: the pieces it lists, as one data set ---
    pa = exp["parallel"]
    path = os.path.join(root, pa["file"])
    before = errors.text()
    r = vtk.vtkXMLPPolyDataReader()
    r.SetFileName(path)
    r.Update()
    new = errors.text()[len(before):]
    check(r.GetErrorCode() == 0 and "ERROR" not in new and "Warning" not in new, f"{path}: VTK reported: {new.strip()}")
    check(r.GetNumberOfPieces() == pa["pieces"], f"{path}: {r.GetNumberOfPieces()} pieces, expected {pa['pieces']}")
    p, q = r.GetOutput(), read_polydata(os.path.join(root, pa["same_as"]), errors)
    check(p.GetPoints() is not None, f"{path}: no points")
    if q is not None and p.GetPoints() is not None:
        check(p.GetNumberOfPoints() == q.GetNumberOfPoints() and p.GetNumberOfVerts() == q.GetNumberOfVerts(),
              f"{path}: {p.GetNumberOfPoints()} points, {p.GetNumberOfVerts()} vertices")
        same = vtk_to_numpy(p.GetPoints().GetData()).tolist() == vtk_to_numpy(q.GetPoints().GetData()).tolist()
        names = [q.GetPointData().GetArrayName(k) for k in range(q.GetPointData().GetNumberOfArrays())]
        for name in names:
            a, b = p.GetPointData().GetArray(name), q.GetPointData().GetArray(name)
            same = same and a is not None and a.GetDataType() == b.GetDataType() and \
                a.GetNumberOfComponents() == b.GetNumberOfComponents() and \
                vtk_to_numpy(a).tolist() == vtk_to_numpy(b).tolist()
        check(same, f"{path}: not the points and arrays of {pa['same_as']}")
        check(field(p, "TimeValue") == field(q, "TimeValue") and field(p, "step") == field(q, "step"),
              f"{path}: TimeValue and step")
        print(f"{pa['file']}: {r.GetNumberOfPieces()} piece(s), {p.GetNumberOfPoints()} points, the arrays of {pa['same_as']}")

    if failures:
        print("FAIL:\n  " + "\n  ".join(failures))
        return 1
    print("OK: VTK read every file with the expected counts and values")
    return 0


if __name__ == "__main__":
    sys.exit(main())
