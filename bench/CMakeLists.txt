# Benchmarks: timed commands that print their figures (see README, "Benchmarks").
