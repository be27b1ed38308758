# Readers and writers: HDF5 run files (+ XDMF sidecar), LIGGGHTS/LAMMPS dumps, EDEM CSV; series
# of files read as one run.
add_library(flowlayer_io
  reader.cpp
  runfile.cpp
  state_file.cpp
  liggghts.cpp
  edem.cpp
  series.cpp
  detail/text.cpp
  detail/block_source.cpp
  detail/dump_atoms.cpp
  detail/csv.cpp
  detail/hdf5.cpp
  detail/global_heap.cpp
  provenance.cpp
  detail/xdmf.cpp
  detail/durable.cpp
  detail/run_layout.cpp
  detail/partial_run.cpp
  crash_point.cpp
)
target_include_directories(flowlayer_io PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(flowlayer_io PRIVATE ${HDF5_DEFINITIONS} H5_USE_110_API)
target_link_libraries(flowlayer_io PUBLIC flowlayer_frame PRIVATE ${HDF5_C_LIBRARIES} ZLIB::ZLIB fmt::fmt OpenMP::OpenMP_CXX flowlayer_warnings)
