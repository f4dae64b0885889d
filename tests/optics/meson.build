# tests of optics
