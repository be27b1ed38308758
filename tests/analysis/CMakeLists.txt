# tests/analysis: filled by the analysis work
