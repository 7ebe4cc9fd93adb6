"""Recordings: the real BDS force-plate trial, CSV uploads, messages for malformed files."""

import numpy as np
import pytest

from screwzmp.errors import InvalidInputError, RecordingFormatError
from screwzmp.zmp import bundled_recording, load_recording


def test_bds_trial_cop_matches_the_lab_to_1e_6_m():
    rec = bundled_recording("BDS00001")
    assert len(rec) == 6000 and rec.rate_hz == pytest.approx(100.0)
    cop = rec.cop()  # from Fx..Mz, plate origin in the surface (dz = 0)
    err = np.abs(cop[:, :2] - rec.cop_lab).max()  # the lab's COPx, COPy were in cm
    assert err < 1e-6
    assert 0.07 < np.abs(rec.cop_lab[:, 0]).max() < 0.1  # metres, not centimetres


def test_csv_with_units_is_converted_to_si():
    text = "t,Fx[N],Fy[N],Fz[kN],Mx[N.mm],My[N.mm],Mz[N.mm],COPx[mm],COPy[mm]\n" \
           "0.0,1,2,0.5,1000,-2000,0,4,2\n0.01,1,2,0.5,1000,-2000,0,4,2\n"
    r = load_recording(text)
    assert r.forces[0].tolist() == [1, 2, 500]
    assert r.moments[0].tolist() == [1, -2, 0]
    assert r.cop()[0, :2] == pytest.approx([0.004, 0.002])
    assert r.cop_lab[0] == pytest.approx([0.004, 0.002])
    r2 = load_recording(b"Fx;Fy;Fz;Mx;My;Mz\n0;0;100;1;-2;0\n")
    assert r2.time is None and r2.cop()[0, :2] == pytest.approx([0.02, 0.01])


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "empty"),
        ("Fx,Fy,Fz\n1,2,3\n", "no column for Mx, My, Mz"),
        ("Fx,Fy,Fz,Mx,My,Mz\n", "no rows"),
        ("Fx,Fy,Fz,Mx,My,Mz\n1,2,3,4,5\n", "line 2 has 5 values"),
        ("Fx,Fy,Fz,Mx,My,Mz\n1,2,3,4,5,6\n1,2,abc,4,5,6\n", "line 3, column 'Fz': 'abc' is not a number"),
        ("Fx,Fy,Fz,Mx,My,Mz\n1,2,nan,4,5,6\n", "NaN or infinity"),
        ("Fx[lbf],Fy,Fz,Mx,My,Mz\n1,2,3,4,5,6\n", "not understood"),
        ("Fx,Fx,Fy,Fz,Mx,My,Mz\n1,1,2,3,4,5,6\n", "appears twice"),
        (b"\xff\xfe\x00", "not a text file"),
        ("missing_file.csv", "no such recording file"),
    ],
)
def test_malformed_files_get_readable_messages(text, message):
    with pytest.raises(RecordingFormatError, match=message):
        load_recording(text)


def test_cop_series_keeps_one_sample_in_step_and_compares_on_all():
    rec = bundled_recording("BDS00001")
    full = rec.cop_series()
    assert np.array_equal(full["cop"], rec.cop()[:, :2], equal_nan=True)
    assert np.array_equal(full["time"], rec.time) and np.array_equal(full["cop_lab"], rec.cop_lab)
    thin = rec.cop_series(step=7)
    n = len(rec)
    assert len(thin["cop"]) == len(thin["time"]) == len(thin["cop_lab"]) == -(-n // 7)
    assert np.array_equal(thin["cop"], full["cop"][::7], equal_nan=True)
    assert np.array_equal(thin["time"], rec.time[::7])
    # the comparison with the lab is over every sample, not only the ones kept
    assert thin["max_difference"] == full["max_difference"] < 1e-6
    # without the lab's columns: no comparison
    csv = "Fx,Fy,Fz,Mx,My,Mz\n" + "".join(f"{i},1,{700 + i},2,3,0\n" for i in range(10))
    plain = load_recording(csv).cop_series(step=3)
    assert set(plain) == {"time", "cop"} and plain["time"] is None and len(plain["cop"]) == 4
    for bad in (0, -1, 1.5, True):
        with pytest.raises(InvalidInputError):
            rec.cop_series(step=bad)
