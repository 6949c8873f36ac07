"""The FMU archive: fmpy's validation, the FMU Manipulation Toolbox check,
and a shared library that links only against the C runtime."""

import re
import subprocess
import sys
import zipfile
from pathlib import Path

from fmpy.validation import validate_fmu

# Dynamic dependencies a portable Linux FMU may have.
ALLOWED_NEEDED = re.compile(r"^(libc|libm|libgcc_s|libdl|libpthread|librt|ld-linux[-\w]*)\.so")


def test_fmpy_validation_finds_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_archive_layout(fmu_path):
    with zipfile.ZipFile(fmu_path) as archive:
        names = set(archive.namelist())
        assert {"modelDescription.xml", "binaries/linux64/ActiveArm.so",
                "documentation/index.html"} <= names
        assert all(info.compress_type == zipfile.ZIP_DEFLATED for info in archive.infolist())


def test_fmutool_check_reports_no_error(fmu_path):
    fmutool = Path(sys.executable).with_name("fmutool")
    result = subprocess.run([str(fmutool), "-input", fmu_path, "-check"],
                            capture_output=True, text=True, timeout=300)
    output = result.stdout + result.stderr
    assert result.returncode == 0, output
    assert not re.search(r"^\s*(ERROR|CRITICAL)\b", output, re.MULTILINE), output
    assert "compliant with FMI-2.0" in output, output


def test_shared_library_needs_only_the_c_runtime(unzipped):
    library = Path(unzipped) / "binaries" / "linux64" / "ActiveArm.so"
    dynamic = subprocess.run(["readelf", "-d", str(library)], capture_output=True,
                             text=True, check=True).stdout
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]", dynamic)
    assert needed, dynamic
    unexpected = [n for n in needed if not ALLOWED_NEEDED.match(n)]
    assert unexpected == [], f"unexpected NEEDED entries: {unexpected}"
