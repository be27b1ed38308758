# tests/export: `flowlayer export` — the decks' values against numbers derived from the setup
# (Young's moduli, time step, rotation, LAMMPS' per-pair coefficients, meshes), and the decks run
# by Debian's liggghts and lmp against flowlayer's run of the same state (skipped when missing).
flowlayer_add_gtest(NAME test_export PREFIX "export." DISCOVERY_TIMEOUT 30
  SOURCES
    test_export_deck.cpp
    test_export_engines.cpp
  LIBS flowlayer_export flowlayer_sim flowlayer_setup flowlayer_io flowlayer_dem
)
target_compile_definitions(test_export PRIVATE FLOWLAYER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
