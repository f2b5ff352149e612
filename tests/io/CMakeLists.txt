# Import and export: one folder per format, testing it against the real files in tests/data.
add_subdirectory(bvh)
add_subdirectory(gltf_import)
add_subdirectory(gltf_export)
add_subdirectory(clip_files)
