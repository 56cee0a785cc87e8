# One static library per pipeline stage (README.md); src/app wires them into the program.
# src/version: the build's version and git commit, which the outputs carry.
add_subdirectory(version)
add_subdirectory(sph)
add_subdirectory(scene)
add_subdirectory(report)
add_subdirectory(material)
add_subdirectory(site)
add_subdirectory(rundir)
add_subdirectory(probe)
add_subdirectory(assess)
add_subdirectory(pages)
add_subdirectory(app)
