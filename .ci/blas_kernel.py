"""The OpenBLAS kernel numpy runs on here, and a second one for CI to run the numerical tests under.

`python .ci/blas_kernel.py` prints the kernel (OpenBLAS's core name) that numpy's bundled OpenBLAS selected, under
the current environment (OPENBLAS_CORETYPE if set, else the CPU). `--second` prints a kernel whose arithmetic
differs from it, which this CPU can run, and which OpenBLAS really selects when asked (checked in a subprocess); or
nothing if there is none. The kernels with fused multiply-add (Haswell, Zen, SkylakeX, ...) and those without
(Sandybridge, Nehalem, ...) round differently, so the second is taken from the other family: on an FMA machine
Sandybridge (AVX without FMA; Nehalem where the CPU lacks AVX), on a machine without FMA Haswell if the CPU has
AVX2 and FMA, else Nehalem.
"""

from __future__ import annotations

import ctypes
import glob
import os
import subprocess
import sys
from pathlib import Path

FMA_KERNELS = {"haswell", "zen", "skylakex", "cooperlake", "sapphirerapids", "excavator", "steamroller"}


def corename() -> str:
    import numpy

    libs = sorted(glob.glob(str(Path(numpy.__file__).parent.parent / "numpy.libs" / "*openblas*")))
    for lib in libs:
        handle = ctypes.CDLL(lib)
        for symbol in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename", "openblas_get_corename64_",
                       "openblas_get_corename"):
            function = getattr(handle, symbol, None)
            if function is not None:
                function.restype = ctypes.c_char_p
                return function().decode()
    return ""


def cpu_flags() -> set[str]:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("flags"):
                return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


def candidate(own: str, flags: set[str]) -> str:
    if own.lower() in FMA_KERNELS:
        return "Sandybridge" if "avx" in flags else "Nehalem"
    if {"avx2", "fma"} <= flags:
        return "Haswell"
    if own.lower() != "nehalem" and "sse4_2" in flags:
        return "Nehalem"
    return ""


def selected(kernel: str) -> str:
    """The core name OpenBLAS selects with OPENBLAS_CORETYPE=`kernel`."""
    env = {**os.environ, "OPENBLAS_CORETYPE": kernel}
    out = subprocess.run([sys.executable, __file__], env=env, capture_output=True, text=True, check=True)
    return out.stdout.strip()


def main(argv) -> int:
    own = corename()
    if "--second" not in argv:
        print(own)
        return 0
    second = candidate(own, cpu_flags()) if own else ""
    if second and selected(second).lower() not in ("", own.lower()):
        print(second)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
