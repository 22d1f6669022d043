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

# The particle loops (window_integrator.cpp) are written to vectorise; with AVX2 + FMA they run
# about twice as fast. Used when the build host has them (binaries then need such a CPU);
# -DFBMR_MRSIM_AVX2=OFF builds the portable x86-64 baseline instead.
option(FBMR_MRSIM_AVX2 "build mrsim's particle loops for AVX2 + FMA if the build host has them" ON)
if(FBMR_MRSIM_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXSourceRuns)
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                        FBMR_HOST_HAS_AVX2_FMA)
  if(FBMR_HOST_HAS_AVX2_FMA)
    set_source_files_properties(window_integrator.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  endif()
endif()
