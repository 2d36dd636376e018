#!/usr/bin/env python3
"""Checks that an XDMF file written by fluidbed is well-formed XML with the expected structure
(Xdmf > Domain > temporal Grid collection, a Time per step, topology dimensions consistent with
the attribute dimensions) and lists every HDF5 dataset it names as FILE<TAB>DATASET<TAB>DIMS, FILE
resolved against the XDMF's folder. With --h5 (needs h5py) it also opens each dataset and compares
its shape. Exit status 1 on the first problem, with a message naming it.

Usage: python3 scripts/check_xdmf.py RUN_DIR/run.xdmf [--h5]
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET


def fail(message):
    print(f"check_xdmf: {message}", file=sys.stderr)
    sys.exit(1)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("xdmf")
    parser.add_argument("--h5", action="store_true", help="open every dataset with h5py and compare its shape")
    args = parser.parse_args()
    try:
        root = ET.parse(args.xdmf).getroot()
    except ET.ParseError as e:
        fail(f"{args.xdmf}: not well-formed XML: {e}")
    if root.tag != "Xdmf":
        fail(f"root element is {root.tag}, not Xdmf")
    domain = root.find("Domain")
    series = domain.find("Grid") if domain is not None else None
    if series is None or series.get("CollectionType") != "Temporal":
        fail("no temporal Grid collection under Domain")
    base = os.path.dirname(os.path.abspath(args.xdmf))
    items = []
    times = []
    for step in series.findall("Grid"):
        t = step.find("Time")
        if t is None:
            fail(f"grid {step.get('Name')}: no Time")
        times.append(float(t.get("Value")))
        for grid in step.findall("Grid"):
            topology = grid.find("Topology")
            kind = topology.get("TopologyType")
            if kind == "3DCoRectMesh":
                nodes = [int(v) for v in topology.get("Dimensions").split()]
                cells = [n - 1 for n in nodes]
            elif kind == "Polyvertex":
                cells = [int(topology.get("NumberOfElements"))]
            else:
                fail(f"unexpected topology {kind}")
            for attribute in grid.findall("Attribute"):
                dims = [int(v) for v in attribute.find("DataItem").get("Dimensions").split()]
                if dims[: len(cells)] != cells:
                    fail(f"{step.get('Name')}/{grid.get('Name')}/{attribute.get('Name')}: dimensions {dims} do not "
                         f"match the topology's {cells}")
            for item in grid.iter("DataItem"):
                if item.get("Format") != "HDF":
                    continue
                file, _, dataset = item.text.strip().partition(":")
                dims = [int(v) for v in item.get("Dimensions").split()]
                items.append((os.path.join(base, file), dataset, dims))
    if times != sorted(times) or len(set(times)) != len(times):
        fail(f"times are not strictly increasing: {times}")
    if args.h5:
        import h5py

        for file, dataset, dims in items:
            with h5py.File(file, "r") as f:
                if dataset not in f:
                    fail(f"{file}: no dataset {dataset}")
                if list(f[dataset].shape) != dims:
                    fail(f"{file}:{dataset}: shape {list(f[dataset].shape)}, the XDMF says {dims}")
    for file, dataset, dims in items:
        print(f"{file}\t{dataset}\t{' '.join(map(str, dims))}")


if __name__ == "__main__":
    main()
