"""A PEP 517 build backend for `pip install .` (in-tree, standard library only: Debian 12 packages
no backend for CMake projects). It configures and builds the module with CMake + Ninja for the
interpreter running pip (in build/pip-<python tag>, reused between runs), then packs the package
the build assembled (python/facet in the build tree) into a wheel. docs/python.md, "Installing".
"""

import base64
import hashlib
import os
import subprocess
import sys
import sysconfig
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NAME = "facet"


def _version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        for line in f:
            if line.startswith("project(facet VERSION"):
                return line.split("VERSION")[1].split()[0]
    raise RuntimeError("facet_build: no version in CMakeLists.txt")


def _tag():
    impl = f"cp{sys.version_info.major}{sys.version_info.minor}"
    plat = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{impl}-{impl}-{plat}"


def _build():
    # FACET_BUILD_DIR: package an existing build of this interpreter's module (the test does).
    # That build is only brought up to date, never reconfigured.
    build = os.environ.get("FACET_BUILD_DIR")
    if not build:
        build = os.path.join(ROOT, "build", f"pip-{_tag()}")
        subprocess.run(["cmake", "-S", ROOT, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                        f"-DPython_EXECUTABLE={sys.executable}", "-DFACET_BUILD_TESTS=OFF", "-DFACET_BUILD_BENCH=OFF"],
                       check=True, stdout=sys.stderr)
    subprocess.run(["cmake", "--build", build, "--target", "facet_python", "--parallel", str(os.cpu_count() or 1)],
                   check=True, stdout=sys.stderr)
    return os.path.join(build, "python", "facet")


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{arcname},sha256={digest},{len(data)}"


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    package = _build()
    version = _version()
    dist_info = f"{NAME}-{version}.dist-info"
    wheel_name = f"{NAME}-{version}-{_tag()}.whl"
    files = {}
    for name in sorted(os.listdir(package)):
        path = os.path.join(package, name)
        if os.path.isfile(path) and (name.endswith((".py", ".pyi", ".so")) or name == "py.typed"):
            with open(path, "rb") as f:
                files[f"{NAME}/{name}"] = f.read()
    files[f"{dist_info}/METADATA"] = (
        f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {version}\n"
        "Summary: The microfacet BRDF toolkit: Disney BRDF evaluation, sampling, verification and a path tracer\n"
        "Requires-Dist: numpy\n").encode()
    files[f"{dist_info}/WHEEL"] = (
        f"Wheel-Version: 1.0\nGenerator: facet_build\nRoot-Is-Purelib: false\nTag: {_tag()}\n").encode()
    record = [_record_line(k, v) for k, v in files.items()] + [f"{dist_info}/RECORD,,"]
    files[f"{dist_info}/RECORD"] = ("\n".join(record) + "\n").encode()
    tmp = os.path.join(wheel_directory, wheel_name + ".part")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for k, v in files.items():
            z.writestr(k, v)
    os.replace(tmp, os.path.join(wheel_directory, wheel_name))  # never a half-written wheel
    return wheel_name


def get_requires_for_build_wheel(config_settings=None):
    return []
