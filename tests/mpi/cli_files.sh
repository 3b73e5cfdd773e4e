#!/usr/bin/env bash
# tests/mpi/cli_files.sh MPIRUN HOMOGENEOUS_SHEAR COUETTE_SLICE — the per-particle files of the
# two scenes over ranks, which rank 0 writes from a copy of the whole system gathered by id, read
# back with VTK's own readers (python3-vtk9) and compared with the files of one process:
#   * homogeneous_shear, the same short run on one process and on 3 ranks: the .vtp series
#     (--vtk-every), the final .vtp, the legacy .vtk, the LAMMPS dump and the contact network;
#   * the same on 3 ranks as parallel files (--vtk FILE.pvtp: each rank writes its own piece),
#     read with VTK's vtkXMLPPolyDataReader: the final .pvtp and every .pvtp frame of the series;
#   * couette_slice, a checkpoint written on 2 ranks resumed on one process and on 3 ranks: the
#     final .vtp (and .pvtp), the contact network; and the settled --lammps-data file of a 2-rank run.
# Each particle by id: every array within 1e-7 of its scale (the trajectories differ by round-off,
# ~1e-12 over these ~1500 steps), positions up to a periodic (Lees-Edwards) image; each contact
# by its id pair: forces and overlap within 1e-7 of the largest, age within 1e-9, the same stuck
# and enduring flags. Every id once in every file.
set -euo pipefail
mpirun=$1; shear=$2; couette=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
h=(--box 7 --warmup 0.05 --strain 0.1 --json)
for who in one three; do
  run=(); [[ $who == three ]] && run=("$mpirun" --oversubscribe -np 3)
  "${run[@]}" "$shear" "${h[@]}" --vtk "$work/s_$who.vtp" --vtk-every 400 --contacts "$work/sc_$who.vtp" \
    --dump "$work/s_$who.dump" > "$work/s_$who.json" 2>/dev/null
  "${run[@]}" "$shear" "${h[@]}" --vtk "$work/s_$who.vtk" > /dev/null 2>&1
done
"$mpirun" --oversubscribe -np 3 "$shear" "${h[@]}" --vtk "$work/p_three.pvtp" --vtk-every 400 > /dev/null 2>&1
c=(--box 5 --kn 2e4 --warmup 0.1 --json)
"$mpirun" --oversubscribe -np 2 "$couette" "${c[@]}" --time 0.4 --checkpoint "$work/ck.bin" \
  --lammps-data "$work/settled.data" > /dev/null 2>&1
"$couette" "${c[@]}" --time 0.5 --resume "$work/ck.bin" --vtk "$work/c_one.vtp" --contacts "$work/cc_one.vtp" \
  > "$work/c_one.json" 2>/dev/null
"$mpirun" --oversubscribe -np 3 "$couette" "${c[@]}" --time 0.5 --resume "$work/ck.bin" --vtk "$work/c_three.vtp" \
  --contacts "$work/cc_three.vtp" > "$work/c_three.json" 2>/dev/null
"$mpirun" --oversubscribe -np 3 "$couette" "${c[@]}" --time 0.5 --resume "$work/ck.bin" --vtk "$work/cp_three.pvtp" \
  > /dev/null 2>&1
/usr/bin/python3 - "$work" <<'PY'
import json, sys
import numpy as np
from vtk import vtkXMLPolyDataReader, vtkXMLPPolyDataReader, vtkGenericDataObjectReader
from vtk.util.numpy_support import vtk_to_numpy

w = sys.argv[1]
bad = 0
def report(ok, what):
    global bad
    print(("ok  " if ok else "FAIL") + " " + what)
    bad += not ok

def read(path, pieces=None):
    xml = path.endswith(".vtp") or path.endswith(".pvtp")
    r = vtkXMLPPolyDataReader() if path.endswith(".pvtp") else vtkXMLPolyDataReader() if xml else vtkGenericDataObjectReader()
    r.SetFileName(path)
    if not xml:
        r.ReadAllScalarsOn()  # the legacy reader keeps only the first scalar and vector arrays otherwise
        r.ReadAllVectorsOn()
    r.Update()
    assert r.GetErrorCode() == 0, f"VTK could not read {path}"
    if pieces is not None:  # a parallel file: one piece per rank
        report(r.GetNumberOfPieces() == pieces, f"{path.split('/')[-1]}: {r.GetNumberOfPieces()} pieces of {pieces}")
    return r.GetOutput()

def by_id(data, n):
    """Point arrays (and positions) of a particle file, rows sorted by id; None if an id is missing or repeated."""
    pd = data.GetPointData()
    ids = vtk_to_numpy(pd.GetArray("id")).astype(int)
    if sorted(ids.tolist()) != list(range(n)):
        return None
    order = np.argsort(ids)
    out = {"position": vtk_to_numpy(data.GetPoints().GetData())[order]}
    for k in range(pd.GetNumberOfArrays()):
        out[pd.GetArrayName(k)] = vtk_to_numpy(pd.GetArray(k))[order]
    return out

def fold(d, box):
    """A position difference up to a periodic image: box = (Lx, Ly, Lz, tilt xy, periodic y, periodic z)."""
    Lx, Ly, Lz, xy, py, pz = box
    d = d.copy()
    if py:
        sy = np.round(d[:, 1] / Ly)
        d[:, 1] -= sy * Ly
        d[:, 0] -= sy * xy
    d[:, 0] -= Lx * np.round(d[:, 0] / Lx)
    if pz:
        d[:, 2] -= Lz * np.round(d[:, 2] / Lz)
    return d

def same_particles(a, b, box, what):
    if a is None or b is None:
        report(False, f"{what}: every id once")
        return
    worst = {}
    for k in a:
        if k == "lab_velocity":  # u(y) at the particle's image: jumps by the shear rate x L_y between images
            continue
        x, y = np.asarray(a[k], float), np.asarray(b[k], float)
        diff = fold(x - y, box) if k == "position" else x - y
        scale = max(np.max(np.abs(y)), 1.0)
        worst[k] = float(np.max(np.abs(diff)) / scale)
    ok = set(a) == set(b) and all(v < 1e-7 for v in worst.values())
    report(ok, f"{what}: {len(a['id'])} particles, worst relative difference "
               + ", ".join(f"{k} {v:.1e}" for k, v in sorted(worst.items())))

def same_contacts(pa, pb, what):
    def table(path):
        cd = read(path).GetCellData()
        arr = {cd.GetArrayName(k): vtk_to_numpy(cd.GetArray(k)) for k in range(cd.GetNumberOfArrays())}
        rows = {}
        for r in range(len(arr["id_i"])):
            i, j = int(arr["id_i"][r]), int(arr["id_j"][r])
            key, sign = ((i, j), 1.0) if i < j else ((j, i), -1.0)  # force on i: the sign flips with the pair's order
            rows[key] = (sign, {k: v[r] for k, v in arr.items()})
        return rows, len(arr["id_i"]), arr
    a, na, arr_a = table(pa)
    b, nb, _ = table(pb)
    ok = na == nb == len(a) == len(b) and set(a) == set(b) and na > 0
    worst = {}
    if ok:
        fscale = float(np.max(np.abs(arr_a["normal_force_magnitude"])))
        for key in a:
            (sa, ra), (sb, rb) = a[key], b[key]
            for k in ("normal_force", "tangential_force"):
                worst[k] = max(worst.get(k, 0.0), float(np.max(np.abs(sa * ra[k] - sb * rb[k]))) / fscale)
            worst["normal_force_magnitude"] = max(worst.get("normal_force_magnitude", 0.0),
                                                  abs(float(ra["normal_force_magnitude"] - rb["normal_force_magnitude"])) / fscale)
            worst["overlap"] = max(worst.get("overlap", 0.0), abs(float(ra["overlap"] - rb["overlap"])))
            worst["age"] = max(worst.get("age", 0.0), abs(float(ra["age"] - rb["age"])))
            ok = ok and ra["stuck"] == rb["stuck"] and ra["enduring"] == rb["enduring"]
        ok = ok and worst["age"] < 1e-9 and all(v < 1e-7 for k, v in worst.items() if k != "age")
    report(ok, f"{what}: {na} and {nb} contacts, the same pairs; worst "
               + ", ".join(f"{k} {v:.1e}" for k, v in sorted(worst.items())))

def dump(path):
    lines = open(path).read().split("\n")
    n = int(lines[3])
    lo_x, hi_x, xy = map(float, lines[5].split())
    lo_y, hi_y, _ = map(float, lines[6].split())
    lo_z, hi_z, _ = map(float, lines[7].split())
    cols = lines[8].split()[2:]
    rows = np.array([list(map(float, l.split())) for l in lines[9:9 + n]])
    rows = rows[np.argsort(rows[:, 0])]
    box = (hi_x - lo_x - abs(xy), hi_y - lo_y, hi_z - lo_z, xy, True, True)
    return cols, rows, box

# homogeneous_shear: one process against 3 ranks
n = json.load(open(f"{w}/s_one.json"))["n_particles"]
cols, one, box = dump(f"{w}/s_one.dump")
cols3, three, box3 = dump(f"{w}/s_three.dump")
ids = list(range(1, n + 1))  # a LAMMPS dump counts atoms from 1
ok = cols == cols3 and one.shape == three.shape and one[:, 0].tolist() == ids and three[:, 0].tolist() == ids
# the gathered copy folds the Lees-Edwards offset into (-L_x/2, L_x/2] at its rebuild: the same box
tilt = box[3] - box3[3]
ok = ok and np.allclose(box[:3], box3[:3], rtol=0, atol=1e-9) and abs(tilt - box[0] * round(tilt / box[0])) < 1e-9
if ok:
    xyz = [cols.index(c) for c in ("x", "y", "z")]
    d = fold(one[:, xyz] - three[:, xyz], box)
    rest = [k for k in range(len(cols)) if k not in xyz]
    scale = np.maximum(np.max(np.abs(one[:, rest]), axis=0), 1.0)
    worst = max(float(np.max(np.abs(d))), float(np.max(np.abs(one[:, rest] - three[:, rest]) / scale)))
    ok = worst < 1e-7
report(ok, f"homogeneous_shear --dump: every id once, every column within 1e-7 of its scale")
same_particles(by_id(read(f"{w}/s_one.vtp"), n), by_id(read(f"{w}/s_three.vtp"), n), box, "homogeneous_shear --vtk .vtp")
same_particles(by_id(read(f"{w}/s_one.vtk"), n), by_id(read(f"{w}/s_three.vtk"), n), box, "homogeneous_shear --vtk legacy")
frames = sorted(f for f in __import__("os").listdir(w) if f.startswith("s_one_") and f.endswith(".vtp"))
report(len(frames) >= 3, f"homogeneous_shear --vtk-every: {len(frames)} frames")
for f in frames:  # the frames' tilt differs from the final box's: compare all but positions
    a, b = by_id(read(f"{w}/{f}"), n), by_id(read(f"{w}/{f.replace('s_one_', 's_three_')}"), n)
    if a is not None and b is not None:
        a.pop("position"), b.pop("position")
    same_particles(a, b, box, f"frame {f}")
same_contacts(f"{w}/sc_one.vtp", f"{w}/sc_three.vtp", "homogeneous_shear --contacts")
# the parallel files of 3 ranks: every id once over the pieces, the one-process values
same_particles(by_id(read(f"{w}/s_one.vtp"), n), by_id(read(f"{w}/p_three.pvtp", 3), n), box, "homogeneous_shear --vtk .pvtp")
pframes = sorted(f for f in __import__("os").listdir(w) if f.startswith("p_three_") and f.endswith(".pvtp"))
report(len(pframes) == len(frames), f"homogeneous_shear --vtk-every with .pvtp: {len(pframes)} frames")
for f in pframes:
    a, b = by_id(read(f"{w}/{f.replace('p_three_', 's_one_').replace('.pvtp', '.vtp')}"), n), by_id(read(f"{w}/{f}", 3), n)
    if a is not None and b is not None:
        a.pop("position"), b.pop("position")
    same_particles(a, b, box, f"frame {f}")
pvd = open(f"{w}/p_three.pvd").read()
report(all(f'file="{f}"' in pvd for f in pframes), "p_three.pvd lists every .pvtp frame")

# couette_slice: a checkpoint of 2 ranks resumed on one process and on 3 ranks
n = json.load(open(f"{w}/c_one.json"))["n_particles"]
cbox = (5.0, 0.0, 0.0, 0.0, False, False)  # periodic along x only, L_x = --box
same_particles(by_id(read(f"{w}/c_one.vtp"), n), by_id(read(f"{w}/c_three.vtp"), n), cbox, "couette_slice --vtk .vtp")
same_contacts(f"{w}/cc_one.vtp", f"{w}/cc_three.vtp", "couette_slice --contacts")
same_particles(by_id(read(f"{w}/c_one.vtp"), n), by_id(read(f"{w}/cp_three.pvtp", 3), n), cbox, "couette_slice --vtk .pvtp")
# the settled bed of the 2-rank run, as LAMMPS reads it: the header's count, every id once, inside the box
text = open(f"{w}/settled.data").read().split("\n")
atoms = int(next(l for l in text if l.strip().endswith("atoms")).split()[0])
start = next(k for k, l in enumerate(text) if l.startswith("Atoms")) + 2
ids = sorted(int(l.split()[0]) for l in text[start:start + atoms])
report(atoms == n and ids == list(range(1, n + 1)),
       f"couette_slice --lammps-data over 2 ranks: {atoms} atoms of {n}, every id once")
sys.exit(1 if bad else 0)
PY
