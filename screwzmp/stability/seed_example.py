"""The numbers printed in seed 000, section 27.4.3 (example) and Tables 27.3, 27.4, as data.

These are the seed's own printed values, kept verbatim (with their extraction errors, which are
documented here and checked in ``tests/test_stability_seed_example.py``), so that the library's
formulas can be checked against them and the lesson can show them. Nothing here is computed.

Subsystem numbering of the example (seed 000, text after eq. 27.85; Fig. 27.25 renumbers the
nine sagittal DOFs 1..9, 1 being the unpowered joint under the stance foot):

====  ==========================  ============  ======================================
 i    Fig. 27.25 joint             actuator      20-link model (Table 27.2) joint
====  ==========================  ============  ======================================
 1    3 stance knee                M1            q5
 2    4 stance hip (sagittal)      M2            q6
 3    5 swing hip (sagittal)       M2            q11
 4    6 swing knee                 M1            q12
 5    7 swing ankle                M1            q13
 6    8 trunk                      M2            q16 (frontal, per the Table 27.4 caption)
 7    9 trunk                      M2            q15 (sagittal)
 8*   1 unpowered + 2 stance ankle M1 (ankle)    q2 (unpowered, sagittal) + q4 (ankle)
====  ==========================  ============  ======================================

The actuator assignment follows Table 27.3 (M1 at joints 2, 3, 6, 7; M2 at 4, 5, 8, 9), and is
confirmed by the printed Lyapunov matrices: one H for subsystems 1, 4, 5 and another for
2, 3, 6, 7.

Known extraction errors of the printed text (what the numbers themselves show):

* ``f_z^8`` and ``b_z^8`` are printed with six rows for a five-state subsystem, and the powered
  column of ``f_z^8`` shows 0 where eq. 27.53 puts ``f̄_c = -7e-4`` (actuator M1). The 5×2 / 5
  forms of eq. 27.53 are used here.
* The list of ``V_io`` labels the first value ``V_30`` (a second ``V_30`` follows); and the
  table's own rows imply ``V_o ≈ (2.055, 0.6507, 0.4256, 0.1545, 0.7517, 0.7395, 0.1814,
  0.3552)``: the printed 0.65 is ``V_20``, not ``V_10``, the printed ``V_20 = 1.0399`` fits no
  row, and ``V_80`` is 0.355 rather than the printed 0.3291 (see
  :func:`screwzmp.stability.aggregation.implied_level_constants`).
* The trailing "2", "3", "1" after the ``G·V_o`` rows are stray characters, not entries.
* With the printed ``H^8`` and ``V_80`` (either value), the region X̃_8 reaches
  |Δq_N| ≈ 0.036 rad, beyond the ±0.01 rad printed for the unpowered joint, and only
  0.0038 rad of the ankle's ±0.077 rad: the two composite limits fit if they are swapped
  (``Δq_z^1`` = ±0.077 for the unpowered joint, ``Δq_z^2`` = ±0.01 for the ankle). The other
  seven regions lie inside their printed limits.
* Law 3's printed G rows 2 and 7 lack entries that law 2 has (0.172, 0.003; 0.198) while its
  G·V_o and η are law 2's; row 7 recomputes to -4.10 instead of the printed -3.95.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "ACTUATOR_OF_SUBSYSTEM",
    "A_Z8_PRINTED",
    "B_Z8_PRINTED",
    "COMPOSITE_C0",
    "COMPOSITE_D1",
    "COMPOSITE_D2",
    "COMPOSITE_FN",
    "CONTROL_LAWS",
    "DEVIATIONS_PRINTED",
    "ETA_TABLE_27_4",
    "F_Z8_PRINTED",
    "GV0_TABLE_27_4",
    "G_TABLE_27_4",
    "H8_PRINTED",
    "H_M1_PRINTED",
    "H_M2_PRINTED",
    "SUBSYSTEM_JOINTS_20",
    "V0_PRINTED",
]

#: actuator of subsystems 1..8 (8 = the ankle inside the composite subsystem).
ACTUATOR_OF_SUBSYSTEM = ("M1", "M2", "M2", "M1", "M1", "M2", "M2", "M1")

#: the 20-link model joints (Table 27.2 numbering) of subsystems 1..7, then the composite pair.
SUBSYSTEM_JOINTS_20 = ("q5", "q6", "q11", "q12", "q13", "q16", "q15", ("q2", "q4"))

COMPOSITE_C0 = 0.882
COMPOSITE_FN = 0.01387
COMPOSITE_D1 = (-80.0, -10.0, 0.0)
COMPOSITE_D2 = (300.0, 100.0)

#: A_z^{8*} as printed after eq. 27.85.
A_Z8_PRINTED = np.array(
    [
        [0.0, 1.0, 0.0, 0.0, 0.0],
        [0.882, 0.0, -80.0, -10.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0],
        [300.0, 100.0, 0.0, -3.0, 0.13],
        [0.0, 0.0, 0.0, -100000.0, -450.0],
    ]
)
#: f_z^8 as printed (six rows, powered column all zero: an extraction error, see module doc).
F_Z8_PRINTED = np.array([[0, 0], [0.01387, 0], [0, 0], [0, 0], [0, 0], [0, 0]], dtype=float)
#: b_z^8 as printed (six rows: an extraction error).
B_Z8_PRINTED = np.array([0, 0, 0, 0, 0, 2000.0])

H8_PRINTED = np.array(
    [
        [100422.00, 33545.10, 8660.65, -98.68, 0.02],
        [33545.10, 11425.23, -3273.52, -335.46, -0.07],
        [8660.65, -3273.52, 183099.94, 8965.84, 1.95],
        [-98.68, -335.46, 8965.84, 1097.767, 0.086],
        [0.02, -0.07, 1.95, 0.086, 0.0009],
    ]
)
#: H^i for i = 1, 4, 5 (actuator M1).
H_M1_PRINTED = np.array(
    [[62777.42, 2291.71, 0.56], [2291.71, 161.15, 0.02], [0.56, 0.02, 0.00011]]
)
#: H^i for i = 2, 3, 6, 7 (actuator M2).
H_M2_PRINTED = np.array(
    [[32912.207, 408.621, 4.535], [408.621, 6.482, 0.065], [4.535, 0.065, 0.0092]]
)

#: allowed joint deviations (rad): subsystems 1..7, then the composite's (unpowered, ankle).
DEVIATIONS_PRINTED = (0.044, 0.0422, 0.0126, 0.03, 0.03, 0.099, 0.01, (0.01, 0.077))

#: the V_io as printed, in printed order (the first label reads "V_30" in the text).
V0_PRINTED = np.array([0.65, 1.0399, 0.4256, 0.1545, 0.75166, 0.7395, 0.1814, 0.3291])

CONTROL_LAWS = (
    "law 1: local + force feedback (27.37) + global ZMP feedback (27.44)",
    "law 2: local gains (27.38) + global ZMP feedback (27.44)",
    "law 3: local control (27.37) only",
)


def _g_rows():
    # Table 27.4: for each subsystem row i, three rows (laws 1, 2, 3), 8 columns.
    rows = {
        1: [[-53.92, 0, 0, 0, 0, 0, 0, 0], [-50.91, 0, 0, 0, 0, 0, 0, 0], [-50.91, 0, 0, 0, 0, 0, 0, 0]],
        2: [
            [0, -2404.16, 0, 0, 0, 0, 0, 0],
            [0, -2360.11, 0, 0, 0, 0.172, 0.003, 0],
            [0, -2360.11, 0, 0, 0, 0, 0, 0],
        ],
        3: [[6.021, 0, -76.15, 0, 0, 0, 0, 0], [6.491, 0, -73.88, 0, 0, 0, 0, 0], [6.491, 0, -73.88, 0, 0, 0, 0, 0]],
        4: [[0, 0, 0, -5114.02, 0, 0, 0, 0], [0, 0, 0, -4761.15, 0, 0, 0, 0], [0, 0, 0, -4761.15, 0, 0, 0, 0]],
        5: [[0, 0, 0, 0, -789.58, 0, 0, 0], [0, 0, 0, 0, -764.16, 0, 0, 0], [0, 0, 0, 0, -764.16, 0, 0, 0]],
        6: [[6.351, 0, 0, 0, 0, -67.56, 0, 0], [6.767, 0, 0, 0, 0, -66.40, 0, 0], [6.767, 0, 0, 0, 0, -66.40, 0, 0]],
        7: [
            [0, 0.89, 0, 0, 0, 0, -32.84, 0],
            [0.045, 1.547, 0, 0, 0, 0.198, -28.86, 0.109],
            [0.045, 1.547, 0, 0, 0, 0, -28.86, 0.109],
        ],
        8: [
            [1.236, 16.534, 0, 16.375, 7.77, 11.14, 70.52, -218.31],
            [1.544, 17.505, 0, 20.465, 6.93, 11.99, 67.1, -216.53],
            [3.242, 22.87, 3.8, 43.052, 2.29, 16.72, 47.86, -206.7],
        ],
    }
    return np.array([[rows[i][law] for i in range(1, 9)] for law in range(3)], dtype=float)


#: G of Table 27.4, shape (3 laws, 8, 8).
G_TABLE_27_4 = _g_rows()
#: G·V_o of Table 27.4, shape (3 laws, 8).
GV0_TABLE_27_4 = np.array(
    [
        [-110.81, -1564.4, -20.03, -790.28, -593.5, -36.91, -5.38, -34.82],
        [-104.63, -1535.6, -18.1, -735.75, -574.4, -35.2, -3.95, -32.93],
        [-104.63, -1535.6, -18.1, -735.75, -574.4, -35.2, -3.95, -20.84],
    ]
)
#: η of Table 27.4 (the shrinkage β_i of eq. 27.77), shape (3 laws, 8).
ETA_TABLE_27_4 = np.array(
    [
        [53.92, 2404.16, 47.08, 5114.01, 789.6, 49.9, 29.64, 98.04],
        [50.91, 2359.92, 42.54, 4761.14, 764.16, 47.6, 21.78, 92.7],
        [50.91, 2359.92, 42.54, 4761.14, 764.16, 47.6, 21.78, 58.67],
    ]
)
