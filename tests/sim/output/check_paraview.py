#!/usr/bin/python3
"""Opens an mpsquake result.xmf with ParaView's readers (test helper of
tests/sim/test_output.cpp; needs Debian's python3-paraview).

    check_paraview.py XMF SNAPSHOTS PARTICLES [--bonds N0,N1,...]

With the XDMF (2) reader and with Xdmf3ReaderS: SNAPSHOTS time steps, and at
each one an unstructured grid of PARTICLES points and as many poly-vertex
cells, carrying the snapshot fields and the fixed ones, its geometry moving
between steps. With --bonds: beside it at snapshot k a grid of Nk polyline
cells (the broken bonds; 1 for a snapshot without any: the zero-length
segment) over PARTICLES fixed points. Exit status 1 and a message on the
first failure.
"""
import sys

from paraview import servermanager as sm
from paraview.simple import Delete, XDMFReader, Xdmf3ReaderS

FIELDS = ["ux", "uy", "vx", "vy", "theta", "p", "sxx", "syy", "sxy", "id", "material", "x0", "y0"]


def fail(msg):
    print(f"check_paraview: {msg}", file=sys.stderr)
    sys.exit(1)


VTK_POLY_VERTEX, VTK_POLY_LINE = 2, 4


def leaves(d):
    """The datasets of a (multi-block / multi-piece) output, in order."""
    if d is None:
        return []
    if d.IsA("vtkMultiBlockDataSet"):
        return [x for b in range(d.GetNumberOfBlocks()) for x in leaves(d.GetBlock(b))]
    if d.IsA("vtkMultiPieceDataSet"):
        return [x for b in range(d.GetNumberOfPieces()) for x in leaves(d.GetPiece(b))]
    return [d]


def of_type(ds, cell_type):
    return [d for d in ds if d.GetNumberOfCells() > 0 and d.GetCellType(0) == cell_type]


def main():
    xmf, snapshots, particles = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    bonds = None
    if "--bonds" in sys.argv[4:]:
        bonds = [int(x) for x in sys.argv[sys.argv.index("--bonds") + 1].split(",")]
    for name, make in (("XDMFReader", lambda: XDMFReader(FileNames=[xmf])),
                       ("Xdmf3ReaderS", lambda: Xdmf3ReaderS(FileName=[xmf]))):
        r = make()
        times = list(r.TimestepValues or [])
        if len(times) != snapshots:
            fail(f"{name}: {len(times)} time steps, expected {snapshots}")
        bounds = []
        for k, t in enumerate(times):
            r.UpdatePipeline(t)
            ds = leaves(sm.Fetch(r))
            pv = of_type(ds, VTK_POLY_VERTEX)
            if len(pv) != 1:
                fail(f"{name} t={t}: {len(pv)} poly-vertex grids, expected 1")
            data = pv[0]
            lines = of_type(ds, VTK_POLY_LINE)
            if bonds is not None:
                if len(lines) != 1 or lines[0].GetNumberOfCells() != bonds[k] or \
                        lines[0].GetNumberOfPoints() != particles:
                    fail(f"{name} t={t}: broken bonds {[(d.GetNumberOfCells(), d.GetNumberOfPoints()) for d in lines]}"
                         f", expected {bonds[k]} polylines over {particles} points")
                if k > 0 and lines[0].GetBounds() != first_bond_bounds:
                    fail(f"{name} t={t}: the broken bonds' geometry moves (it is the reference positions)")
                first_bond_bounds = lines[0].GetBounds()
            elif lines:
                fail(f"{name} t={t}: broken bonds in a run without them")
            if data.GetNumberOfPoints() != particles or data.GetNumberOfCells() != particles:
                fail(f"{name} t={t}: {data.GetNumberOfPoints()} points, "
                     f"{data.GetNumberOfCells()} cells, expected {particles}")
            pd = data.GetPointData()
            missing = [f for f in FIELDS if pd.GetArray(f) is None]
            if missing:
                fail(f"{name} t={t}: no point arrays {missing}")
            bounds.append(data.GetBounds())
        if snapshots > 1 and len(set(bounds)) == 1:
            fail(f"{name}: the geometry does not move")
        Delete(r)


if __name__ == "__main__":
    main()
