"""Bad input raises kneesim.InputError with the file, line, key and value; nothing
crashes the interpreter."""

import pytest

import kneesim


def test_input_error_is_a_value_error_and_numerical_error_a_runtime_error():
    assert issubclass(kneesim.InputError, ValueError)
    assert issubclass(kneesim.NumericalError, RuntimeError)


def test_an_unknown_parameter_key():
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.Model(parameters={"patellar_tendon.stiffnes_N_per_mm": 300})
    e = caught.value
    assert e.file == "parameters"
    assert e.key == "patellar_tendon.stiffnes_N_per_mm"
    assert e.value == "300"
    assert e.line is None
    assert "unknown parameter" in str(e)


def test_a_bad_parameter_value():
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.Model(parameters={"patellar_tendon.stiffness_N_per_mm": "stiff"})
    assert caught.value.key == "patellar_tendon.stiffness_N_per_mm"
    assert caught.value.value == "stiff"
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.Model(parameters={"patellar_tendon.stiffness_N_per_mm": -5.0})
    assert caught.value.value == "-5.0"
    assert "out of range" in str(caught.value)
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.Model(parameters={"patellar_tendon.stiffness_N_per_mm": [1, 2]})
    assert caught.value.value == "[1, 2]"


def test_a_bad_load_file_line(short_loads, scratch):
    lines = short_loads.read_text().splitlines(keepends=True)
    data_lines = [i for i, line in enumerate(lines) if line.strip() and not line.startswith("#")]
    bad = data_lines[5]  # the fifth sample after the header
    cells = lines[bad].rstrip("\n").split(",")
    header = lines[data_lines[0]].rstrip("\n").split(",")
    fz = [i for i, h in enumerate(header) if h.strip().lower().startswith("fz")][0]
    cells[fz] = "12x"
    lines[bad] = ",".join(cells) + "\n"
    path = scratch / "bad_loads.csv"
    path.write_text("".join(lines))
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.load_series(path)
    e = caught.value
    assert e.file == str(path)
    assert e.line == bad + 1
    assert e.column == header[fz].strip()
    assert e.value == "12x"


def test_bad_arguments_name_themselves():
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.load_series("/nonexistent/loads.csv")
    assert caught.value.file == "/nonexistent/loads.csv"
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.activity("moonwalk")
    assert caught.value.file == "activity" and caught.value.value == "moonwalk"
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.Model(implant="generated:9")
    assert caught.value.file == "implant" and caught.value.value == "9"
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.Model(implant="/nonexistent/implant.toml")
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.load_series(kneesim.data_folders()[0] + "/loads/knee_bend.csv", side="up")
    assert caught.value.file == "side" and caught.value.value == "up"


def test_a_run_into_someone_elses_folder_is_refused(scratch, short_loads):
    folder = scratch / "not-a-run"
    folder.mkdir()
    (folder / "notes.txt").write_text("mine")
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.Model().run(kneesim.load_series(short_loads).head(3), out=folder, progress=False)
    assert str(folder) in caught.value.file
    assert (folder / "notes.txt").read_text() == "mine"


def test_numpy_scalars_are_numbers():
    import numpy as np
    model = kneesim.Model(parameters={"patellar_tendon.stiffness_N_per_mm": np.float64(750.5),
                                      "patellar_tendon.lines": np.int64(3)})
    assert model.parameters["patellar_tendon.stiffness_N_per_mm"] == "750.5"
    assert model.parameters["patellar_tendon.lines"] == "3"
    with pytest.raises(kneesim.InputError) as caught:
        kneesim.Model(parameters={"patellar_tendon.lines": np.float64(2.5)})
    assert caught.value.key == "patellar_tendon.lines" and caught.value.value == "2.5"
