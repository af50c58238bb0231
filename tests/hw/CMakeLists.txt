# tests of hw/
