# tests/tools: filled by the tools work
