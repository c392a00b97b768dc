"""What the seed paper prints, transcribed as data (so the code can check it, not copy it).

Source: Z. Wu, Y. Sun, F. Ni, Y. Liu, H. Liu, "Design and Simulation of an Accelerometer Allocation
Scheme for Six-dimensional Acceleration Sensor" (HIT). Each constant names the equation or table.
Coefficients are over the nine unknowns of the paper's model, in the order
(p''x, p''y, p''z, w'x, w'y, w'z, wx*wy, wx*wz, wy*wz); entries of w' and rate products are in units
of a (Eq. 19) or 1/a (Eq. 10).
"""

from __future__ import annotations

# Table I: sensor, position / a, sensitive axis.
TABLE_I = (
    ("A1", (1, 0, 0), (0, 0, 1)),
    ("A2", (1, 0, 0), (0, 1, 0)),
    ("A3", (0, 0, -1), (1, 0, 0)),
    ("A4", (0, 0, -1), (0, 1, 0)),
    ("A5", (-1, 0, 0), (0, 0, 1)),
    ("A6", (-1, 0, 0), (0, 1, 0)),
    ("A7", (0, 1, 0), (0, 0, 1)),
    ("A8", (0, 1, 0), (-1, 0, 0)),
    ("A9", (0, 0, 1), (0, 1, 0)),
    ("A10", (0, 0, 1), (1, 0, 0)),
    ("A11", (0, -1, 0), (0, 0, 1)),
    ("A12", (0, -1, 0), (-1, 0, 0)),
)

UNKNOWN_SYMBOLS = ("p''_bx", "p''_by", "p''_bz", "w'_bx", "w'_by", "w'_bz",
                   "w_bx w_by", "w_bx w_bz", "w_by w_bz")

# Eq. 19, as printed: A_i = sum of coefficient * unknown (w' and rate products times a).
EQ19_PRINTED = {
    "A1": {"p''_bz": 1, "w'_by": -1, "w_bx w_bz": 1},
    "A2": {"p''_by": 1, "w'_bz": 1, "w_bx w_by": 1},
    "A3": {"p''_bx": 1, "w'_by": -1, "w_bx w_bz": -1},
    "A4": {"p''_by": 1, "w'_bx": 1, "w_by w_bz": -1},
    "A5": {"p''_bz": 1, "w'_by": 1, "w_bx w_bz": -1},
    "A6": {"p''_by": 1, "w'_bz": -1, "w_bx w_by": -1},
    "A7": {"p''_bz": 1, "w'_bx": 1, "w_by w_bz": 1},
    "A8": {"p''_bx": -1, "w'_bz": 1, "w_bx w_by": -1},
    "A9": {"p''_by": 1, "w'_bx": -1, "w_by w_bz": 1},
    "A10": {"p''_bx": 1, "w'_by": 1, "w_bx w_bz": 1},
    "A11": {"p''_bz": 1, "w'_bx": -1, "w_by w_bz": -1},
    "A12": {"p''_bx": -1, "w'_bz": -1, "w_bx w_by": 1},
}

# Eq. 10, as printed: rows are the nine unknowns, entries multiplied by 4 (rows 1-3) or by 4a (rows 4-9).
# The printed last row has 13 entries for 12 accelerometers; it is transcribed as printed.
EQ10_PRINTED = (
    (0, 0, 1, 0, 0, 0, 0, -1, 0, 1, 0, -1),
    (0, 1, 0, 1, 0, 1, 0, 0, 1, 0, 0, 0),
    (1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 0),
    (0, 0, 0, 1, 0, 0, 1, 0, -1, 0, -1, 0),
    (-1, 0, -1, 0, 0, 0, 0, 0, 0, 1, 0, 0),
    (0, 1, 0, 0, 0, -1, 0, 1, 0, 0, 0, -1),
    (0, 1, 0, 0, 0, -1, 0, -1, 0, 0, 0, 1),
    (1, 0, -1, 0, -1, 0, 0, 0, 0, 1, 0, 0),
    (0, 0, 0, -1, 0, 0, 1, 0, 0, 0, -1, 0, 0),
)

# Eq. 7, as printed: Omega_b^2 entries as {monomial: coefficient}, monomials "xx", "xy", ... of w.
EQ7_PRINTED = (
    ({"yy": -1, "zz": -1}, {"xy": 1}, {"xz": 1}),
    ({"xy": 1}, {"xx": -1, "zz": -1}, {"yz": 1}),
    ({"xy": 1}, {"xz": 1}, {"xx": -1, "yy": -1}),
)

# Table II, as printed: configuration, reference layout file that reproduces it, p''GDOP, w'GDOP, GDOP.
TABLE_II_PRINTED = (
    ("Six accelerometer cube layout [13]", ("chen-cube-6",), 1.2247, 1.2247, 1.7321),
    ("Nine accelerometer space arrangement [15]", ("zou-nine-a", "zou-nine-b"), 1.0000, 1.0408, 1.6073),
    ("Twelve accelerometer space arrangement [19]", ("schopp-four-triads-12",), 0.8660, 1.2247, 1.7748),
    ("Another twelve accelerometer layout structure [20]", ("wang-edges-12", "wang-tetra-triads-12"),
     0.8860, 1.2247, 1.5),
    ("Twelve accelerometer spherical arrangement (this paper)", ("paper-spherical-12",), 0.8660, 0.8660, 1.2247),
)

# Table III, as printed: direction, sensors, unknown combinations ({symbol: sign}, None where garbled),
# the printed text of each, and the printed "Redundancy" entry.
TABLE_III_PRINTED = (
    ("X", ("A3", "A8", "A10", "A12"),
     ({"p''_bx": 1}, {"w'_by": 1, "w_bx w_bz": 1}, None),
     ("p''_bx", "w'_by + w_bx w_bz", "W'bz_WbxWby"), 4),
    ("Y", ("A2", "A4", "A6", "A9"),
     ({"p''_by": 1}, {"w'_bz": 1, "w_bx w_bz": 1}, {"w'_bx": 1, "w_by w_bz": 1}),
     ("p''_by", "w'_bz + w_bx w_bz", "w'_bx + w_by w_bz"), 4),
    ("Z", ("A1", "A5", "A7", "A11"),
     ({"p''_bz": 1}, {"w'_by": 1, "w_bx w_bz": -1}, {"w'_bx": 1, "w_by w_bz": 1}),
     ("p''_bz", "W'by-WbxWbz", "w'_bx + w_by w_bz"), 4),
)

# Section II-D: "the number of combinations of equations for the final solution is 64".
SUBSETS_PRINTED = 64

# Eq. 25, as printed: the last entry (symbol, index) of each of its three reading vectors.
EQ25_PRINTED = {"actual": ("a_r", 12), "ideal": ("a", 13), "errors": ("a_r", 12)}
