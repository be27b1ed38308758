# tests/dem: filled by the dem work
