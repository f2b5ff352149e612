# Tests of the playback MCM (written with it).
