"""Builds facet's extension module with the project's CMake (target _facet) and packages it with
python/facet/*.py. Used by `pip install --no-build-isolation .`; `make python` is the in-tree way.

Where the extension is built:
- FACET_BUILD_DIR, if set: that CMake build folder (configured there if it is not one yet);
- else build/, when it is a configured build for an interpreter of the same extension ABI as
  the one running pip: only the target _facet is brought up to date there, so the libraries
  already built are reused (nothing is rebuilt when `make python` ran before);
- else build/pip, configured for this interpreter (tests and benchmarks off; ccache if found).
setuptools' own folders (build, egg-info) go to build/setuptools, none into the sources."""
import os
import pathlib
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent
EXT_SUFFIX = sysconfig.get_config_var("EXT_SUFFIX")


def cached_python(build_dir):
    """The interpreter a configured build folder builds for, or None (not configured)."""
    cache = build_dir / "CMakeCache.txt"
    if not cache.is_file():
        return None
    found = {}
    for line in cache.read_text(errors="replace").splitlines():
        for key in ("_Python3_EXECUTABLE:", "Python3_EXECUTABLE:"):
            if line.startswith(key):
                found[key] = line.split("=", 1)[1].strip()
    return found.get("_Python3_EXECUTABLE:") or found.get("Python3_EXECUTABLE:") or ""


def same_abi(python):
    """The interpreter `python` builds extensions this interpreter can import."""
    try:
        suffix = subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))"],
                                check=True, capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return False
    return suffix == EXT_SUFFIX


def build_dir():
    """(folder, configure): the CMake build folder to use and whether to configure it. A
    configured folder is never configured again (its cache stays as its owner made it)."""
    if os.environ.get("FACET_BUILD_DIR"):
        folder = pathlib.Path(os.environ["FACET_BUILD_DIR"]).resolve()
        return folder, cached_python(folder) is None
    default = ROOT / "build"
    python = cached_python(default)
    if python and same_abi(python):
        return default, False
    private = ROOT / "build" / "pip"
    return private, cached_python(private) is None


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        folder, configure = build_dir()
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve()
        if configure:
            flags = ["-DCMAKE_BUILD_TYPE=Release", f"-DPython3_EXECUTABLE={sys.executable}",
                     "-DFACET_BUILD_TESTS=OFF", "-DFACET_BUILD_BENCH=OFF"]
            if shutil.which("ccache"):
                flags.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
            subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(folder), *flags])
        subprocess.check_call(["cmake", "--build", str(folder), "--target", "_facet",
                               f"-j{os.environ.get('JOBS', '2')}"])
        built = folder / "python" / "facet" / f"_facet{EXT_SUFFIX}"
        if not built.is_file():
            raise RuntimeError(f"{built} was not built (the build folder's Python differs from {sys.executable}; "
                               "set FACET_BUILD_DIR to a new folder)")
        target.parent.mkdir(parents=True, exist_ok=True)
        self.copy_file(str(built), str(target))


(ROOT / "build" / "setuptools").mkdir(parents=True, exist_ok=True)
setup(
    packages=["facet"],
    package_dir={"": "python"},
    ext_modules=[Extension("facet._facet", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build/setuptools"}, "egg_info": {"egg_base": "build/setuptools"}},
)
