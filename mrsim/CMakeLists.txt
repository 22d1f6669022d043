# The MR acquisition model and reconstruction (docs/mr-sequence.md).
add_library(fbmr_mrsim
  acquisition.cpp
  acquisition_state.cpp
  kspace.cpp
  merge.cpp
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

# No contraction of a * b + c into one fused multiply-add, on any host: like the DEM, mrsim gives
# the same bits wherever it is built and run (one x86-64 baseline binary; an FMA host such as
# aarch64 would otherwise contract by default).
target_compile_options(fbmr_mrsim PRIVATE -ffp-contract=off)
