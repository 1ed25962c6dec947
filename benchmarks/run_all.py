"""Run every benchmark (``make bench``); figures go to BENCHMARKS.md by hand, with the date."""
import importlib
import pkgutil

import benchmarks

for mod in sorted(m.name for m in pkgutil.iter_modules(benchmarks.__path__) if m.name.startswith("bench_")):
    print(f"== {mod}")
    importlib.import_module(f"benchmarks.{mod}").main()
