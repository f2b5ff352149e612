// Benchmark of playback (written with it).
