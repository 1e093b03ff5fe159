import os

for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")   # the CLI's systems are small: BLAS threads only contend (Snakefile)

from elastocap.cli import main  # noqa: E402

raise SystemExit(main())
