# Benchmarks (Google Benchmark). Figures are reported as ratios measured in one run.
