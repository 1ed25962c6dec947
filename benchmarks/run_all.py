"""Run every benchmark (``make bench``); the DEM suite (benchmarks.dem) updates BENCHMARKS.md itself."""
import importlib
import pkgutil

import benchmarks

for mod in sorted(m.name for m in pkgutil.iter_modules(benchmarks.__path__) if m.name.startswith("bench_")):
    print(f"== {mod}")
    importlib.import_module(f"benchmarks.{mod}").main()

print("== benchmarks.dem (suite)")
importlib.import_module("benchmarks.dem").main([])
