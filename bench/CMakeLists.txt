# Benchmarks: executables and scripts that measure; never pass/fail tests.
add_executable(average_bench average_bench.cpp)
target_link_libraries(average_bench PRIVATE fbmr_average fbmr_simulate OpenMP::OpenMP_CXX)
fbmr_warnings(average_bench)

add_executable(stream_sink stream_sink.cpp)
target_link_libraries(stream_sink PRIVATE fbmr_common)
fbmr_warnings(stream_sink)

add_executable(mrsim_bench mrsim_bench.cpp)
target_link_libraries(mrsim_bench PRIVATE fbmr_mrsim OpenMP::OpenMP_CXX)
fbmr_warnings(mrsim_bench)

add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE fbmr_dem OpenMP::OpenMP_CXX)
fbmr_warnings(dem_bench)

add_executable(coupled_bench coupled_bench.cpp)
target_link_libraries(coupled_bench PRIVATE fbmr_coupling OpenMP::OpenMP_CXX)
fbmr_warnings(coupled_bench)

add_executable(bandwidth_bench bandwidth_bench.cpp)
target_link_libraries(bandwidth_bench PRIVATE OpenMP::OpenMP_CXX)
fbmr_warnings(bandwidth_bench)
