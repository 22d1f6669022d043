# Unit tests of mrsim/ (one per source file) and the pipeline tests of the mrsim stage.
set(mr_test_libs fbmr_mrsim fbmr_mrsim_stage)
fbmr_add_gtest(NAME mrsim_fast_sincos_test SOURCES fast_sincos_test.cpp LIBS ${mr_test_libs})
fbmr_add_gtest(NAME mrsim_sequence_test SOURCES sequence_test.cpp LIBS ${mr_test_libs})
fbmr_add_gtest(NAME mrsim_slice_test SOURCES slice_test.cpp LIBS ${mr_test_libs})
fbmr_add_gtest(NAME mrsim_phase_order_test SOURCES phase_order_test.cpp LIBS ${mr_test_libs})
fbmr_add_gtest(NAME mrsim_window_integrator_test SOURCES window_integrator_test.cpp LIBS ${mr_test_libs})
fbmr_add_gtest(NAME mrsim_reconstruct_test SOURCES reconstruct_test.cpp LIBS ${mr_test_libs})
fbmr_add_gtest(NAME mrsim_acquisition_test SOURCES acquisition_test.cpp LIBS ${mr_test_libs})
fbmr_add_gtest(NAME mrsim_acquisition_state_test SOURCES acquisition_state_test.cpp LIBS ${mr_test_libs})

# Pipeline tests: simulate + mrsim (+ average, compare) linked over ipc on small kinematic scenes.
foreach(t rest_plug gulf_stream phase_order replay merge)
  fbmr_add_script_test(NAME mrsim_pipeline_${t} SCRIPT tests/mrsim/${t}_test.sh TIMEOUT 240)
endforeach()
fbmr_add_script_test(NAME mrsim_host_independent SCRIPT tests/mrsim/host_independent_test.sh TIMEOUT 60)
