"""The machine a timing was measured on: processor, cores and library versions, stated beside every timing."""

import os
import platform


def machine_info() -> dict[str, str]:
    """The processor, core count and library versions, for stating beside timings."""
    import networkx
    import numpy
    import pandas
    import scipy

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {"cpu": cpu, "cores": str(os.cpu_count()), "python": platform.python_version(), "numpy": numpy.__version__,
            "scipy": scipy.__version__, "networkx": networkx.__version__, "pandas": pandas.__version__}
