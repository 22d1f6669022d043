# Pipeline tests: linked processes on tiny kinematic scenes (style.md practice 8).
foreach(t
    stream_plug
    stream_tcp_two_subscribers
    slow_subscriber
    subscriber_dies
    publisher_dies
    bad_input
    compare_plug
    quick_pipeline
    dem_pipeline)
  fbmr_add_script_test(NAME pipeline_${t} SCRIPT tests/pipelines/${t}_test.sh TIMEOUT 180)
endforeach()
