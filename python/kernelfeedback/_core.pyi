# stubs: written after the module builds
