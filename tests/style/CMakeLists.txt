# The source layout (docs/style.md practice 16).
fbmr_add_script_test(NAME style_clang_format SCRIPT tests/style/clang_format_test.sh TIMEOUT 120)
