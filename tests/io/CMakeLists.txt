# tests/io: filled by the io work
