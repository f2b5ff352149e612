# One folder per plugin; each builds with live_add_plugin() from the SDK, as an out-of-tree
# plugin would.
add_subdirectory(capture)
add_subdirectory(ik)
add_subdirectory(livescript)
add_subdirectory(locomotion)
add_subdirectory(lua)
add_subdirectory(dynamics)
add_subdirectory(playback)
add_subdirectory(pose)
