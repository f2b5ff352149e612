// Benchmarks of ik (written with it).
