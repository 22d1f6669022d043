# Test tiers (docs/style.md practice 13): unit tests mirror the source tree; pipeline tests are bash
# scripts under ctest; long validation cases carry the label `long` and stay out of the default run.
add_subdirectory(common)
add_subdirectory(simulate)
add_subdirectory(average)
add_subdirectory(compare)
add_subdirectory(mrsim)
add_subdirectory(pipelines)
add_subdirectory(docs)
add_subdirectory(python)
add_subdirectory(style)
