#!/usr/bin/env pvpython
"""Opens a fluidbed run.xdmf with both of ParaView's XDMF readers, "XDMF Reader" (XDMFReader) and
"Xdmf3 Reader S" (Xdmf3ReaderS) (Debian: apt-get install python3-paraview), and prints, per time
step, the blocks, point and cell counts and the arrays ParaView sees, so one can check that
ParaView reads the run as fluidbed meant it. Exit status 1 when a reader fails or a time step has
no data. (The XDMF 3 reader gives the particles as points without vertex cells: show them with
the Point Gaussian representation, or open the file with "XDMF Reader".)

Usage: /usr/bin/python3 scripts/check_xdmf_paraview.py RUN_DIR/run.xdmf   (or pvpython ...)
"""
import argparse
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("xdmf")
    args = parser.parse_args()
    from paraview import servermanager
    from paraview.simple import XDMFReader, Xdmf3ReaderS

    ok = True
    for name, reader in (("XDMFReader", XDMFReader(FileNames=[args.xdmf])),
                         ("Xdmf3ReaderS", Xdmf3ReaderS(FileName=[args.xdmf]))):
        ok &= check(name, reader)
    sys.exit(0 if ok else 1)


def check(reader_name, reader):
    from paraview import servermanager

    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    print(f"{reader_name}: time steps: {len(times)} ({times[0]} .. {times[-1]} s)")
    ok = True
    for t in times:
        reader.UpdatePipeline(t)
        data = servermanager.Fetch(reader)
        it = data.NewIterator()
        it.InitTraversal()
        blocks = 0
        while not it.IsDoneWithTraversal():
            block = it.GetCurrentDataObject()
            points = [block.GetPointData().GetArrayName(i) for i in range(block.GetPointData().GetNumberOfArrays())]
            cells = [block.GetCellData().GetArrayName(i) for i in range(block.GetCellData().GetNumberOfArrays())]
            print(f"  t = {t:g} s: {block.GetClassName()}, {block.GetNumberOfPoints()} points, "
                  f"{block.GetNumberOfCells()} cells, bounds {tuple(round(b, 6) for b in block.GetBounds())}; point arrays {points}; cell arrays {cells}")
            if block.GetNumberOfPoints() == 0:
                ok = False
            blocks += 1
            it.GoToNextItem()
        if blocks == 0:
            print(f"{reader_name}: t = {t:g} s: no blocks", file=sys.stderr)
            ok = False
    return ok


if __name__ == "__main__":
    main()
