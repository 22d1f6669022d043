# The Python side: xarray opens the stages' outputs; the fluidbed_mr reader (python/) reads them
# and writes recordings' XDMF sidecars.
fbmr_add_script_test(NAME python_xarray_outputs SCRIPT tests/python/xarray_outputs_test.sh TIMEOUT 300)
fbmr_add_script_test(NAME python_reader SCRIPT tests/python/reader_test.sh TIMEOUT 300)
fbmr_add_script_test(NAME python_xdmf SCRIPT tests/python/xdmf_test.sh TIMEOUT 300)
