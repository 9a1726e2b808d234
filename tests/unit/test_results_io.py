"""results.h5, the CSV template and ISO-MME 1.6 round-trip a result set exactly."""

import importlib.util

import numpy as np
import pytest

from pedcert.results.csv_io import read_case_csv, write_csv_set
from pedcert.results.hdf5 import read_results_h5, write_results
from pedcert.results.isomme import mme_test_name, write_isomme_set
from pedcert.results.readers import detect_format, read_results
from pedcert.testing import synthetic_case, synthetic_result_set


def _same(a, b):
    assert np.array_equal(a.time_ms, b.time_ms)
    for d in ("sensors", "forces", "head", "energy"):
        da, db = getattr(a, d), getattr(b, d)
        assert set(da) == set(db), d
        for k in da:
            assert np.array_equal(da[k], db[k]), f"{d}/{k}"
    for k in ("added_mass_kg", "timestep_ms", "vehicle_x_mm", "vehicle_vx", "deleted_mass_kg"):
        assert (getattr(a, k) is None) == (getattr(b, k) is None), k
        assert getattr(a, k) is None or np.array_equal(getattr(a, k), getattr(b, k)), k
    for k in ("hit_ms", "hivel", "wad_mm", "model_mass_kg", "h_ms", "c_ms", "status", "time_base"):
        assert getattr(a, k) == getattr(b, k), k


@pytest.fixture(scope="module")
def res():
    r = synthetic_result_set(["FCR40", "SUV30"])
    fcr = r.cases["FCR40"]  # one solid (1.2 g) deleted half-way (PSFAIL); SUV30 has no such channel
    fcr.deleted_mass_kg = np.where(np.arange(len(fcr.time_ms)) >= len(fcr.time_ms) // 2, 1.2e-3, 0.0)
    r.cases["SUV30"] = synthetic_case("SUV30", time_base="raw", c_raw_ms=4.0)
    r.cases["SUV30"].status = "no_head_impact"
    r.cases["SUV30"].message = "ended at the bounded end time"
    return r


def test_hdf5_roundtrip_and_layout(tmp_path, res):
    import h5py

    p = write_results(res, tmp_path / "results.h5")
    with h5py.File(p) as fh:  # issue 8's layout
        g = fh["cases/FCR40"]
        assert g["sensors/HC"].shape == (g["time_ms"].shape[0], 3)
        for name in ("forces/HBM_GV", "head/acc_res", "energy/hourglass", "added_mass_kg", "vehicle/x_mm"):
            assert name in g
        for a in ("c_ms", "h_ms", "hit_ms", "hivel_ms", "wad_mm", "status", "message"):
            assert a in g.attrs
    back = read_results_h5(p)
    for c in res.cases:
        _same(res.cases[c], back.cases[c])
    assert back.cases["SUV30"].message == "ended at the bounded end time"
    assert list(read_results_h5(p, case="SUV30").cases) == ["SUV30"]


def test_csv_roundtrip(tmp_path, res):
    write_csv_set(res, tmp_path / "csv")
    back = read_results(tmp_path / "csv")
    for c in res.cases:
        _same(res.cases[c], back.cases[c])
    header = (tmp_path / "csv" / "FCR40.csv").read_text().splitlines()
    cols = next(ln for ln in header if not ln.startswith("#")).split(",")
    assert (
        cols[0] == "time_ms" and "HC_z_mm" in cols and "force_HBM_GV_kN" in cols and "head_acc_res_g" in cols
    )


def test_csv_errors_name_line_and_column(tmp_path):
    p = tmp_path / "FCR40.csv"
    p.write_text("# case: FCR40\ntime_ms,HC_x_mm,HC_z_mm,speed\n0,1,2,3\n")
    with pytest.raises(ValueError, match="line 2: unknown column 'speed'"):
        read_case_csv(p)
    p.write_text("# case: FCR40\ntime_ms,HC_x_mm,HC_z_mm\n0,1,2\n0.1,abc,2\n")
    with pytest.raises(ValueError, match="line 4, column HC_x_mm: 'abc'"):
        read_case_csv(p)
    p.write_text("# case: FCR40\ntime_ms,HC_x_mm,HC_z_mm\n0,1,2\n0.1,,2\n")
    assert np.isnan(read_case_csv(p).sensors["HC"][1, 0])  # empty cell -> NaN, a finding later


def test_isomme_roundtrip_and_codes(tmp_path, res):
    root = write_isomme_set(res, tmp_path / "iso")
    test = mme_test_name("FCR40")
    assert test == "FCR_40kph_AM50"
    mme = (root / test / f"{test}.mme").read_text().splitlines()
    assert "Data format edition number  :1.6" in mme and "Subtype of the test         :Certification" in mme
    chn = (root / test / "Channel" / f"{test}.chn").read_text()
    for code in (
        "??HEADHC00VHCOX0",
        "??THSP1200VHCOZ0",
        "10VEHCSU00VHFOR0",
        "00EHOUSU00VHEN00",
        "??HEAD??DAVHTI?0",
    ):
        assert code in chn
    back = read_results(root)
    for c in res.cases:
        _same(res.cases[c], back.cases[c])


def test_isomme_converts_units(tmp_path, res):
    root = write_isomme_set(synthetic_result_set(["FCR40"]), tmp_path / "iso")
    chan = root / "FCR_40kph_AM50" / "Channel"
    f = next(p for p in chan.glob("FCR_40kph_AM50.0*") if "??HEADHC00VHCOZ0" in p.read_text())
    lines = f.read_text().splitlines()
    i0 = next(i for i, ln in enumerate(lines) if ":" not in ln)
    lines = [ln.replace(":mm", ":m") if ln.startswith("Unit") else ln for ln in lines[:i0]] + [
        repr(float(x) / 1000.0) for x in lines[i0:]
    ]
    f.write_text("\n".join(lines) + "\n")
    back = read_results(root)
    assert np.allclose(
        back.cases["FCR40"].sensors["HC"][:, 2], res.cases["FCR40"].sensors["HC"][:, 2], rtol=1e-12
    )


def test_detect_format_and_errors(tmp_path, res):
    write_results(res, tmp_path / "run" / "results.h5")
    assert detect_format(tmp_path / "run") == "pedcert"
    with pytest.raises(ValueError, match="cannot tell the result format"):
        read_results(tmp_path)
    with pytest.raises(ValueError, match="no such file"):
        read_results(tmp_path / "absent")


@pytest.mark.skipif(
    importlib.util.find_spec("pedcert.results.lsdyna") is not None, reason="LS-DYNA reader present"
)
def test_lsdyna_not_in_this_build(tmp_path):
    (tmp_path / "binout0000").write_bytes(b"x")
    with pytest.raises(ValueError, match="not available in this build"):
        read_results(tmp_path / "binout0000", fmt="lsdyna")


def test_malformed_inputs_name_the_problem(tmp_path):
    import h5py

    p = tmp_path / "FCR40.csv"
    p.write_text("# case: FCR40\ntime_ms,HC_x_mm,HC_z_mm\n")
    with pytest.raises(ValueError, match="no data rows"):
        read_case_csv(p)
    p.write_text("# case: FCR40\ntime_ms,HC_x_mm\n0,1\n")
    with pytest.raises(ValueError, match="sensor HC needs x and z"):
        read_case_csv(p)
    h = write_results(synthetic_result_set(["FCR40"]), tmp_path / "r.h5")
    with h5py.File(h, "r+") as fh:
        del fh["cases/FCR40/time_ms"]
    with pytest.raises(ValueError, match="/cases/FCR40/time_ms missing"):
        read_results(h)
    root = write_isomme_set(synthetic_result_set(["FCR40"]), tmp_path / "iso")
    f = root / "FCR_40kph_AM50" / "Channel" / "FCR_40kph_AM50.002"
    f.write_text(f.read_text().replace("Number of samples           :", "Number of samples           :9"))
    with pytest.raises(ValueError, match=r"FCR_40kph_AM50\.002: Number of samples"):
        read_results(root)
