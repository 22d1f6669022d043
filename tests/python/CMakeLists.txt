# The Python side: xarray opens the stages' outputs.
fbmr_add_script_test(NAME python_xarray_outputs SCRIPT tests/python/xarray_outputs_test.sh TIMEOUT 300)
