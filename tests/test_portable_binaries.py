"""The binaries inside each .fmu: one for linux64 that loads on glibc 2.17
and later, one for win64 that needs nothing but Windows' own DLLs, and an
fmpy that sees both platforms. Each library exports the FMI 2.0 and the FMI
3.0 functions, and the FMI 3.0 FMU carries the same two files under the
platform tuples x86_64-linux and x86_64-windows, and one more for
aarch64-linux (which FMI 2.0 has no folder for), also for glibc 2.17. (That each binary runs is tested by
tests/c/run: the .so under valgrind, the .dll under Wine.)"""
import re
import subprocess
import zipfile

import pytest
from fmpy import supported_platforms

from types import SimpleNamespace

from conftest import FMI3_FMUS, FMI_FMUS
from crane.paths import CLOSED_LOOP_FMU, CLOSED_LOOP_FMU3

# The models' FMUs and the closed loop of both (crane-closed-loop), as portable as they.
FMUS = FMI_FMUS + [SimpleNamespace(id="CraneClosedLoop", path=CLOSED_LOOP_FMU, label="CraneClosedLoop")]
FMUS3 = FMI3_FMUS + [SimpleNamespace(id="CraneClosedLoop", path=CLOSED_LOOP_FMU3, label="CraneClosedLoop-fmi3")]

OLDEST_GLIBC = (2, 17)

# DLLs that are part of every Windows 10/11 installation. Anything else (the
# MinGW runtime's libgcc_s_seh-1.dll, libwinpthread-1.dll, ...) would have to
# be shipped beside the FMU's DLL.
WINDOWS_SYSTEM_DLLS = {
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "advapi32.dll",
    "userenv.dll",
    "ws2_32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
}


def _binary(case, tmp_path, platform, ext):
    name = f"binaries/{platform}/{case.id}.{ext}"
    with zipfile.ZipFile(case.path) as z:
        assert name in z.namelist(), f"{case.path.name} has no {name}"
        return z.extract(name, tmp_path)


def _objdump(*args):
    return subprocess.run(["objdump", *args], check=True, capture_output=True, text=True).stdout


@pytest.mark.parametrize("case", FMUS, ids=lambda c: c.id)
def test_fmpy_lists_both_platforms(case):
    assert set(supported_platforms(str(case.path))) >= {"linux64", "win64"}


@pytest.mark.parametrize("case", FMUS, ids=lambda c: c.id)
def test_linux64_needs_at_most_glibc_2_17(case, tmp_path):
    so = _binary(case, tmp_path, "linux64", "so")
    versions = {
        tuple(int(p) for p in v.split("."))
        for v in re.findall(r"GLIBC_([0-9.]+)\b", _objdump("-T", so))
    }
    assert versions, "no versioned glibc symbols found: not a glibc binary?"
    newest = max(versions)
    print(f"{case.id}: newest glibc symbol version {'.'.join(map(str, newest))}")
    assert newest <= OLDEST_GLIBC, f"needs GLIBC_{'.'.join(map(str, newest))}"


@pytest.mark.parametrize("case", FMUS, ids=lambda c: c.id)
def test_win64_needs_only_windows_system_dlls(case, tmp_path):
    dll = _binary(case, tmp_path, "win64", "dll")
    dump = _objdump("-p", dll)
    assert "pei-x86-64" in _objdump("-f", dll), "not an x86-64 Windows DLL"
    imports = {m.lower() for m in re.findall(r"DLL Name: (\S+)", dump)}
    print(f"{case.id}.dll imports {sorted(imports)}")
    assert "kernel32.dll" in imports
    assert imports <= WINDOWS_SYSTEM_DLLS, f"not part of Windows: {imports - WINDOWS_SYSTEM_DLLS}"
    exported = set(re.findall(r"\]\s+(fmi2\w+)", dump))
    assert len(exported) == 34, sorted(exported)
    exported3 = set(re.findall(r"\]\s+(fmi3\w+)", dump))
    assert len(exported3) == 75, sorted(exported3)  # every function of fmi3FunctionTypes.h


@pytest.mark.parametrize("case", FMUS3, ids=lambda c: c.label)
def test_aarch64_linux_needs_at_most_glibc_2_17_and_exports_both_apis(case, tmp_path):
    so = _binary(case, tmp_path, "aarch64-linux", "so")
    # readelf reads an ELF file of any machine (objdump here knows x86 only)
    header = subprocess.run(["readelf", "-h", so], check=True, capture_output=True, text=True).stdout
    assert "AArch64" in header, header
    symbols = subprocess.run(["readelf", "-W", "--dyn-syms", so], check=True, capture_output=True, text=True).stdout
    versions = {tuple(int(p) for p in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)\b", symbols)}
    assert versions and max(versions) <= OLDEST_GLIBC, sorted(versions)
    exported = set(re.findall(r"\bFUNC\s+GLOBAL\s+DEFAULT\s+\d+\s+(fmi[23]\w+)", symbols))
    assert len([f for f in exported if f.startswith("fmi3")]) == 75
    assert len([f for f in exported if f.startswith("fmi2")]) == 34


@pytest.mark.parametrize("fmu2, fmu3", list(zip(FMUS, FMUS3)), ids=[c.id for c in FMUS])
def test_the_fmi3_fmu_carries_the_same_binaries_under_platform_tuples(fmu2, fmu3):
    # fmpy names the FMI 3.0 platform tuples by its FMI 2.0 names
    assert set(supported_platforms(str(fmu3.path))) >= {"linux64", "win64"}
    with zipfile.ZipFile(fmu2.path) as a, zipfile.ZipFile(fmu3.path) as b:
        for old, new, ext in (("linux64", "x86_64-linux", "so"), ("win64", "x86_64-windows", "dll")):
            name = f"{fmu2.id}.{ext}"
            assert b.read(f"binaries/{new}/{name}") == a.read(f"binaries/{old}/{name}"), name
        assert not any(n.startswith(("binaries/linux64", "binaries/win64")) for n in b.namelist())
        assert not any(n.startswith("binaries/aarch64") for n in a.namelist()), "FMI 2.0 names no Arm folder"
