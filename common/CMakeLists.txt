configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/common/version.h @ONLY)

add_library(fbmr_common
  checkpoint_file.cpp
  checksum.cpp
  h5.cpp
  h5_rows.cpp
  map_file.cpp
  map_grid.cpp
  message.cpp
  message_io.cpp
  output_paths.cpp
  progress.cpp
  provenance.cpp
  scene.cpp
  scene_schema.cpp
  slice_config.cpp
  snapshot_file.cpp
  snapshot_values.cpp
  stage.cpp
  stderr_line.cpp
  study.cpp
  ipc_socket.cpp
  stream_keys.cpp
  transport.cpp
)
target_include_directories(fbmr_common
  PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(fbmr_common SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fbmr_common PUBLIC ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
target_link_libraries(fbmr_common
  PUBLIC ${HDF5_C_LIBRARIES} ${HDF5_HL_LIBRARIES} cxxopts::cxxopts
  PRIVATE cppzmq tomlplusplus::tomlplusplus OpenSSL::Crypto OpenMP::OpenMP_CXX)
fbmr_warnings(fbmr_common)
