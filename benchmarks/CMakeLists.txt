# benchmarks: none yet
