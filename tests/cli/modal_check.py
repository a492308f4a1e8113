#!/usr/bin/env python3
"""modal_check.py: checks of `hddyn modal` outputs, used by tests/cli/modal_*.sh.

  vtu FILE NNODES NCELLS NMODES   modes.vtu is well-formed XML of the VTK UnstructuredGrid
                                  schema with consistent array sizes
  freq FILE NMODES                frequencies.csv: header, ascending non-negative
                                  frequencies, cumulative fractions non-decreasing in [0, 1]
  mass DECK SUMMARY               total mass and centre of mass in summary.json equal those
                                  computed here, independently, from the deck (beams: rho A L
                                  with A of RECT/CIRC/PIPE/BOX; shells: rho t area; MASS)
  png FILE...                     files are PNG images
  ccxfreq FILE.dat                prints the frequencies (Hz) of a CalculiX .dat file
  col FILE NAME                   prints a column of a CSV file, one value a line
Exit 0 when the check holds, 1 with a message otherwise.
"""
import csv
import json
import math
import re
import signal
import sys
import xml.etree.ElementTree as ET


def die(msg):
    print("modal_check: " + msg, file=sys.stderr)
    sys.exit(1)


def check_vtu(path, nnodes, ncells, nmodes):
    root = ET.parse(path).getroot()  # raises on malformed XML
    if root.tag != "VTKFile" or root.get("type") != "UnstructuredGrid":
        die("not a VTK UnstructuredGrid file")
    piece = root.find("UnstructuredGrid/Piece")
    if piece is None:
        die("no Piece")
    if int(piece.get("NumberOfPoints")) != nnodes or int(piece.get("NumberOfCells")) != ncells:
        die("Piece has %s points, %s cells" % (piece.get("NumberOfPoints"), piece.get("NumberOfCells")))

    def values(arr):
        return arr.text.split() if arr.text else []

    pts = piece.find("Points/DataArray")
    if len(values(pts)) != 3 * nnodes:
        die("Points has %d numbers" % len(values(pts)))
    cells = {a.get("Name"): a for a in piece.findall("Cells/DataArray")}
    offs = [int(v) for v in values(cells["offsets"])]
    conn = [int(v) for v in values(cells["connectivity"])]
    types = [int(v) for v in values(cells["types"])]
    if len(offs) != ncells or len(types) != ncells or offs[-1] != len(conn):
        die("inconsistent cell arrays")
    if any(c < 0 or c >= nnodes for c in conn):
        die("connectivity index out of range")
    size = {1: 1, 3: 2, 5: 3, 9: 4}
    prev = 0
    for o, t in zip(offs, types):
        if t not in size or o - prev != size[t]:
            die("cell type %d with %d points" % (t, o - prev))
        prev = o
    modes = [a for a in piece.findall("PointData/DataArray") if a.get("Name", "").startswith("mode_")]
    if len(modes) != nmodes:
        die("%d mode arrays, want %d" % (len(modes), nmodes))
    for a in modes:
        if a.get("NumberOfComponents") != "3" or len(values(a)) != 3 * nnodes:
            die("mode array %s has the wrong size" % a.get("Name"))
        v = [float(x) for x in values(a)]
        if not all(math.isfinite(x) for x in v) or max(abs(x) for x in v) > 1 + 1e-12:
            die("mode array %s not finite or not scaled to 1" % a.get("Name"))
    fd = root.find("UnstructuredGrid/FieldData/DataArray")
    if fd is None or len(values(fd)) != nmodes:
        die("FieldData freq_hz missing or of the wrong size")


def check_freq(path, nmodes):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    if head[:2] != ["mode", "freq_hz"]:
        die("header starts %s" % head[:2])
    body = rows[1:]
    if len(body) != nmodes:
        die("%d rows, want %d" % (len(body), nmodes))
    freqs = [float(r[1]) for r in body]
    if any(f < 0 for f in freqs) or any(b < a * (1 - 1e-12) for a, b in zip(freqs, freqs[1:])):
        die("frequencies not ascending and non-negative: %s" % freqs)
    for d in ("ux", "uy", "uz", "rx", "ry", "rz"):
        k = head.index("cum_frac_" + d)
        col = [r[k] for r in body]
        if all(c == "" for c in col):
            continue
        v = [float(c) for c in col]
        if any(b < a - 1e-12 for a, b in zip(v, v[1:])) or v[0] < -1e-12 or v[-1] > 1 + 1e-9:
            die("cum_frac_%s not a non-decreasing fraction: %s" % (d, v))


def parse_deck(path):
    """A small independent reader for the decks of the tests (no *INCLUDE, no GENERATE)."""
    cards = []
    with open(path) as f:
        for raw in f:
            line = raw.strip()
            if not line or line.startswith("**"):
                continue
            if line.startswith("*"):
                parts = [p.strip() for p in line[1:].split(",")]
                params = {}
                for p in parts[1:]:
                    if "=" in p:
                        k, v = p.split("=", 1)
                        params[k.strip().upper()] = v.strip().upper()
                    elif p:
                        params[p.upper()] = None
                cards.append((re.sub(r"\s+", " ", parts[0].upper()), params, []))
            else:
                cards[-1][2].append([x.strip().upper() for x in line.split(",") if x.strip() != ""])
    return cards


def deck_mass(path):
    cards = parse_deck(path)
    nodes, elems, elsets, rho = {}, {}, {}, {}
    mat = None
    for kw, p, data in cards:
        if kw == "NODE":
            for d in data:
                x = [float(v) for v in d[1:]] + [0.0] * (4 - len(d))
                nodes[int(d[0])] = x
        elif kw == "ELEMENT":
            for d in data:
                elems[int(d[0])] = (p["TYPE"], [int(v) for v in d[1:]])
                if "ELSET" in p:
                    elsets.setdefault(p["ELSET"], []).append(int(d[0]))
        elif kw == "ELSET":
            elsets.setdefault(p["ELSET"], []).extend(int(v) for d in data for v in d)
        elif kw == "MATERIAL":
            mat = p["NAME"]
        elif kw == "DENSITY":
            rho[mat] = float(data[0][0])
    total, moment = 0.0, [0.0, 0.0, 0.0]

    def add(m, pts):
        nonlocal total
        total += m
        c = [sum(q[i] for q in pts) / len(pts) for i in range(3)]
        for i in range(3):
            moment[i] += m * c[i]

    for kw, p, data in cards:
        if kw == "BEAM SECTION":
            d = [float(v) for v in data[0]]
            s = p["SECTION"]
            area = {"RECT": lambda: d[0] * d[1], "CIRC": lambda: math.pi * d[0] ** 2,
                    "PIPE": lambda: math.pi * (d[0] ** 2 - (d[0] - d[1]) ** 2),
                    "BOX": lambda: d[0] * d[1] - (d[0] - d[2] - d[4]) * (d[1] - d[3] - d[5])}[s]()
            for e in elsets[p["ELSET"]]:
                a, b = (nodes[n] for n in elems[e][1])
                add(rho[p["MATERIAL"]] * area * math.dist(a, b), [a, b])  # centroid of a line: midpoint
        elif kw == "SHELL SECTION":
            t = float(data[0][0])
            for e in elsets[p["ELSET"]]:
                pts = [nodes[n] for n in elems[e][1]]
                tris = [(pts[0], pts[1], pts[2])] + ([(pts[0], pts[2], pts[3])] if len(pts) == 4 else [])
                for tri in tris:
                    u = [tri[1][i] - tri[0][i] for i in range(3)]
                    v = [tri[2][i] - tri[0][i] for i in range(3)]
                    cr = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
                    add(rho[p["MATERIAL"]] * t * 0.5 * math.sqrt(sum(c * c for c in cr)), list(tri))
        elif kw == "MASS":
            for e in elsets[p["ELSET"]]:
                add(float(data[0][0]), [nodes[elems[e][1][0]]])
    return total, [m / total for m in moment]


def check_mass(deck, summary):
    m, c = deck_mass(deck)
    s = json.load(open(summary))
    # both are sums of the same few dozen terms: agreement to rounding
    if abs(s["total_mass_kg"] - m) > 1e-12 * m:
        die("total mass %r, the deck gives %r" % (s["total_mass_kg"], m))
    size = 1.0
    if any(abs(a - b) > 1e-12 * size for a, b in zip(s["centre_of_mass_m"], c)):
        die("centre of mass %r, the deck gives %r" % (s["centre_of_mass_m"], c))
    print("total mass %.6g kg, centre of mass %s" % (m, ["%.6g" % v for v in c]))


def ccx_freq(path):
    out, on = [], False
    for line in open(path):
        if "E I G E N V A L U E   O U T P U T" in line:
            on = True
            continue
        if on:
            f = line.split()
            if len(f) == 5 and f[0].isdigit():
                out.append(float(f[3]))
            elif out and not line.strip():
                break
    if not out:
        die("no eigenvalue output in " + path)
    print("\n".join("%.10g" % v for v in out))


def main(a):
    if a[0] == "vtu":
        check_vtu(a[1], int(a[2]), int(a[3]), int(a[4]))
    elif a[0] == "freq":
        check_freq(a[1], int(a[2]))
    elif a[0] == "mass":
        check_mass(a[1], a[2])
    elif a[0] == "png":
        for p in a[1:]:
            with open(p, "rb") as f:
                if f.read(8) != b"\x89PNG\r\n\x1a\n":
                    die(p + " is not a PNG")
    elif a[0] == "ccxfreq":
        ccx_freq(a[1])
    elif a[0] == "col":
        with open(a[1]) as f:
            r = csv.DictReader(f)
            for row in r:
                print(row[a[2]])
    else:
        die("unknown check " + a[0])


if __name__ == "__main__":
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # quiet under `| head`
    main(sys.argv[1:])
