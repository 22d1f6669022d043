# The MR acquisition model and reconstruction (mr-sequence.md).
add_library(fbmr_mrsim
  acquisition.cpp
  kspace.cpp
  mr_file.cpp
  phase_order.cpp
  reconstruct.cpp
  sequence.cpp
  window_integrator.cpp
)
target_link_libraries(fbmr_mrsim PUBLIC fbmr_common PRIVATE PkgConfig::FFTW3 OpenMP::OpenMP_CXX)
fbmr_warnings(fbmr_mrsim)

add_library(fbmr_mrsim_stage mrsim_stage.cpp)
target_link_libraries(fbmr_mrsim_stage PUBLIC fbmr_mrsim PRIVATE OpenMP::OpenMP_CXX)
fbmr_warnings(fbmr_mrsim_stage)

add_executable(mrsim main.cpp)
target_link_libraries(mrsim PRIVATE fbmr_mrsim_stage)
fbmr_warnings(mrsim)
