"""All six archives (HydraulicMuscleBundle, MuscleArm, RecruitmentController; FMI 2 and
3) pass fmpy validate and fmutool -check, and are complete to the FMI packaging rules:
metadata, icon, licence texts of the linked crates, and reference results in the layout
of the FMI Cross-Check rules with the FMI-LS-REF manifest (checked here by fmpy's own
cross-check validator on a vendor-repository tree built from the archive's files)."""
import re
import shutil
import subprocess
import sys
import zipfile
from datetime import datetime
from pathlib import Path
from xml.etree import ElementTree

import pytest
from fmpy import read_model_description
from fmpy.cross_check.validate_vendor_repo import validate_test_fmu
from fmpy.validation import validate_fmu

from conftest import BUILD, ROOT

MODELS = ["HydraulicMuscleBundle", "MuscleArm", "RecruitmentController"]
ARCHIVES = [(m, v) for m in MODELS for v in (2, 3)]
LS_REF = "extra/org.fmi-standard.fmi-ls-ref"


def archive(model, version):
    p = BUILD / f"{model}-fmi{version}.fmu"
    if not p.is_file():
        pytest.fail(f"{p} is missing: run scripts/build-fmu.sh first")
    return str(p)


@pytest.mark.parametrize("model,version", ARCHIVES)
def test_fmpy_validate_and_fmutool_check_report_no_problem(model, version):
    fmu = archive(model, version)
    assert validate_fmu(fmu) == []
    fmutool = Path(sys.executable).parent / "fmutool"
    r = subprocess.run([str(fmutool), "-input", fmu, "-check"], capture_output=True, text=True, timeout=300)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert f"No semantic error against the FMI-{version} standard" in out, out
    assert [l for l in out.splitlines() if "ERROR" in l or "WARNING" in l] == [], out


@pytest.mark.parametrize("model,version", ARCHIVES)
def test_the_description_names_author_version_copyright_licence_tool_and_utc_time(model, version):
    md = read_model_description(archive(model, version))
    assert md.modelName == model
    assert md.author and md.copyright and md.license and md.generationTool
    cargo = (ROOT / "Cargo.toml").read_text()
    assert f'version = "{md.version}"' in cargo
    assert "MIT OR Apache-2.0" in md.license
    assert md.generationDateAndTime.endswith("Z")
    datetime.strptime(md.generationDateAndTime, "%Y-%m-%dT%H:%M:%SZ")


@pytest.mark.parametrize("model,version", ARCHIVES)
def test_the_archive_has_its_icon_documentation_and_licence_texts(model, version):
    with zipfile.ZipFile(archive(model, version)) as z:
        names = set(z.namelist())
        icons = ["model.png"] if version == 2 else ["terminalsAndIcons/icon.png", "terminalsAndIcons/icon.svg", "terminalsAndIcons/terminalsAndIcons.xml"]
        for n in icons + ["documentation/index.html", "documentation/licenses/license.txt"]:
            assert n in names, n
        png = z.read(icons[0])
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        if version == 3:
            t = ElementTree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
            assert t.get("fmiVersion") == "3.0" and t.find("GraphicalRepresentation/Icon") is not None
            ElementTree.fromstring(z.read("terminalsAndIcons/icon.svg"))
        text = z.read("documentation/licenses/license.txt").decode()
        # one licence file: the list of crates, then every text in full in the section
        # each crate line names
        assert [n for n in names if n.startswith("documentation/licenses/")] == ["documentation/licenses/license.txt"]
        index = text.split("\n=== ", 1)[0]
        listed = re.findall(r"\[([^\]]+)\]", index)
        assert len(listed) > 30
        for files in listed:
            for f in files.split(", "):
                assert f"\n=== {f} ===\n" in text, f
        assert "Permission is hereby granted, free of charge" in text  # MIT, in full
        assert "TERMS AND CONDITIONS FOR USE, REPRODUCTION, AND DISTRIBUTION" in text  # Apache-2.0
        for crate in ("nalgebra", "serde", "rmp-serde", "toml", "hydromuscle-models"):
            assert re.search(rf"^{crate} \d", index, re.M), crate
        assert "proc-macro" not in index and not re.search(r"^serde_derive ", index, re.M)


@pytest.mark.parametrize("model", MODELS)
def test_reference_results_follow_the_cross_check_rules(model, tmp_path):
    fmu = archive(model, 2)
    d = tmp_path / "fmus" / "2.0" / "cs" / "linux64" / "hydromuscle" / "0.1.0" / model
    d.mkdir(parents=True)
    shutil.copy(fmu, d / f"{model}.fmu")
    with zipfile.ZipFile(fmu) as z:
        manifest = ElementTree.fromstring(z.read(f"{LS_REF}/fmi-ls-manifest.xml"))
        for suffix in ("_ref.csv", "_ref.opt", "_in.csv"):
            (d / f"{model}{suffix}").write_bytes(z.read(f"{LS_REF}/{model}{suffix}"))
        header = z.read(f"{LS_REF}/{model}_ref.csv").decode().splitlines()[0]
        sources = {r.get("source") for r in manifest.findall("Related")}
        for src in sources:
            path = src if not src.startswith("../../") else src[len("../../"):]
            full = path if src.startswith("../../") else f"{LS_REF}/{path}"
            assert full in z.namelist(), src
    assert validate_test_fmu(str(d)) == []
    cols = header.split(",")
    assert cols[0] == '"time"' and 2 <= len(cols) - 1 <= 10
    assert all(c.startswith('"') and c.endswith('"') for c in cols)
    ns = "{http://fmi-standard.org/fmi-ls-manifest}"
    assert manifest.get(f"{ns}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    roles = re.compile(r"(document|requirement|specification|model|parameter|system|testcase|experiment(/(smoke-test|validation|uncertainty-analysis))?|result|method|rationale|report|request|delivery|configuration|signature|serialized-state(/.*)?|meta-data|other)$")
    for r in manifest.findall("Related"):
        assert roles.match(r.get("role")), r.get("role")
    assert (d / f"{model}_ref.csv").stat().st_size < 1e6
