# Filled in by its own work; see tests/CMakeLists.txt.
