# The repository's documents: citations resolve inside docs/, the file formats name everything the
# stages write, the scene-key reference is the schema's, and the example subscriber of
# docs/stream.md works against simulate.
fbmr_add_script_test(NAME docs_citations SCRIPT tests/docs/citations_test.sh TIMEOUT 60)
fbmr_add_script_test(NAME docs_formats SCRIPT tests/docs/formats_test.sh TIMEOUT 300)
fbmr_add_script_test(NAME docs_scene_keys SCRIPT tests/docs/scene_keys_test.sh TIMEOUT 60)
fbmr_add_script_test(NAME docs_subscriber_example SCRIPT tests/docs/subscriber_example_test.sh TIMEOUT 120)
