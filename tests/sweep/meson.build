# tests of the sweep integral
