"""A study file that cannot run is refused before anything is submitted, with the file,
the line and the key in the message, and nothing written to the output folder."""
import pytest

from conftest import FMU2, grid, study_file, sweep
from hydromuscle_sweep.errors import StudyError
from hydromuscle_sweep.study import Study


def refused(path, *needles):
    with pytest.raises(StudyError) as e:
        Study(path)
    msg = str(e.value)
    for n in needles:
        assert n in msg, msg
    return msg


def test_unknown_variable_is_named_with_its_line_and_a_suggestion(tmp_path, fmu2):
    p = study_file(tmp_path, grid([4.54], [0.9]).replace("arm.load_mass", "arm.load_mas"))
    line = p.read_text().splitlines().index('"arm.load_mas" = [4.54]') + 1
    refused(p, f"{p}:{line}", "arm.load_mas is not a variable", "did you mean arm.load_mass")


def test_value_outside_the_model_description_range_is_refused(tmp_path, fmu2):
    p = study_file(tmp_path, grid([4.54], [0.9, 1.2]))
    refused(p, "1.2 is above recruitment.upshift_fraction's max = 1", "modelDescription")


def test_integer_variable_refuses_a_fraction_and_outputs_cannot_be_set(tmp_path, fmu2):
    p = study_file(tmp_path, '[[group]]\n[group.parameters]\n"bundle.units" = [2.5]\n')
    refused(p, "2.5: bundle.units is an integer variable")
    p = study_file(tmp_path, '[[group]]\n[group.parameters]\n"arm.angle" = [0.1]\n')
    refused(p, "arm.angle is not a parameter or input")


def test_unknown_key_and_toml_syntax_error_carry_their_lines(tmp_path, fmu2):
    p = study_file(tmp_path, grid([4.54], [0.9]), extra="stop_tme = 3.0")
    line = p.read_text().splitlines().index("stop_tme = 3.0") + 1
    refused(p, f"{p}:{line}", "study.stop_tme: unknown key")
    p = tmp_path / "broken.toml"
    p.write_text('[study]\nname = "x"\narchive = = 1\n')
    refused(p, f"{p}:3", "not valid TOML")


def test_impossible_combination_is_refused_by_the_fmu_before_submission(tmp_path, fmu2):
    # in range one by one, but 6 units x 3 fibers exceed the FMU's 12 fibers
    body = '[[group]]\nname = "g"\n[group.parameters]\n"bundle.units, bundle.fibers_per_unit" = [[3, 2], [6, 3]]\n'
    p = study_file(tmp_path, body)
    out = tmp_path / "out"
    r = sweep("run", p, "--out", out, "--workers", "0", check=False)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "1 of 2 cases are refused by the FMU at initialisation (nothing was submitted)" in r.stderr
    assert "bundle.units x bundle.fibers_per_unit = 18 exceeds the 12 fibers" in r.stderr
    assert not (out / "results.parquet").exists() and not list(out.glob("parts/*"))


def test_repeated_case_is_refused(tmp_path, fmu2):
    body = grid([4.54], [0.9]) + '\n[[group]]\nname = "again"\n[group.parameters]\n"arm.load_mass" = [4.54]\n"recruitment.upshift_fraction" = [0.9]\n'
    refused(study_file(tmp_path, body), "repeats case 0 of group 'vr'")


def test_designs_expand_as_documented(tmp_path, fmu2):
    body = """
[[group]]
name = "g"
[group.parameters]
"recruitment.upshift_fraction" = { from = 0.7, to = 0.9, count = 3 }
"bundle.units, bundle.fibers_per_unit" = [[2, 3], [3, 2]]
[[group]]
name = "lhs"
design = "latin_hypercube"
samples = 5
seed = 3
[group.parameters]
"arm.load_mass" = { min = 0.0, max = 9.07 }
"bundle.units" = { min = 1, max = 6 }
"""
    s = Study(study_file(tmp_path, body))
    g = [c.values for c in s.cases if c.group == "g"]
    assert [v["recruitment.upshift_fraction"] for v in g] == [0.7, 0.7, 0.8, 0.8, 0.9, 0.9]
    assert {(v["bundle.units"], v["bundle.fibers_per_unit"]) for v in g} == {(2, 3), (3, 2)}
    lhs = [c.values["arm.load_mass"] for c in s.cases if c.group == "lhs"]
    # one draw in each fifth of the range
    assert sorted(int(x / (9.07 / 5)) for x in lhs) == [0, 1, 2, 3, 4]
    assert all(isinstance(c.values["bundle.units"], int) for c in s.cases if c.group == "lhs")
    # the same seed gives the same cases, so the same keys (resume)
    assert [c.key for c in Study(study_file(tmp_path, body)).cases] == [c.key for c in s.cases]
    assert FMU2.name in s.archive.file_name
