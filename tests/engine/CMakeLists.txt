# tests of engine/
