# benchmarks are added as they land
