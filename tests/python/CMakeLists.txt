# The Python side: xarray opens the stages' outputs; the fluidbed_mr reader (python/) reads them,
# writes recordings' XDMF sidecars and plots a coupled run's diagnostics.
fbmr_add_script_test(NAME python_xarray_outputs SCRIPT tests/python/xarray_outputs_test.sh TIMEOUT 600)
fbmr_add_script_test(NAME python_reader SCRIPT tests/python/reader_test.sh TIMEOUT 600)
fbmr_add_script_test(NAME python_xdmf SCRIPT tests/python/xdmf_test.sh TIMEOUT 600)
fbmr_add_script_test(NAME python_plot_diagnostics SCRIPT tests/python/plot_diagnostics_test.sh TIMEOUT 600)
# Needs Debian's python3-paraview (WITH_PARAVIEW=1 scripts/setup.sh: ParaView's own XDMF reader); a minute alone.
fbmr_add_script_test(NAME python_paraview SCRIPT tests/python/paraview_test.sh TIMEOUT 600 LABELS long)
fbmr_add_script_test(NAME python_frame_fields SCRIPT tests/python/frame_fields_test.sh TIMEOUT 600)
