# Pipeline tests: linked processes on tiny kinematic scenes (docs/style.md practice 8).
foreach(t
    stream_plug
    stream_tcp_two_subscribers
    stream_ipc_guard
    stream_double_subscription
    stream_double_subscription_curve
    stream_stall
    stream_part_limit
    stream_curve
    stream_mr_demand
    slow_subscriber
    subscriber_dies
    publisher_dies
    bad_input
    stage_cli
    hostile_input
    hostile_stream
    compare_plug
    slice_thickness
    quick_pipeline
    dem_pipeline
    coupled_pipeline
    coupled_force_balance
    member_stage_dies
    member_variants)
  fbmr_add_script_test(NAME pipeline_${t} SCRIPT tests/pipelines/${t}_test.sh TIMEOUT 180)
endforeach()
# Workflows of several coupled runs each: about a minute on an idle machine, several when loaded.
foreach(t
    study_workflow
    accuracy_cost)
  fbmr_add_script_test(NAME pipeline_${t} SCRIPT tests/pipelines/${t}_test.sh TIMEOUT 900)
endforeach()
# Each runs a member (three stages) three to six times: 20-30 s alone, minutes on a loaded host.
foreach(t resume_kinematic resume_coupled member_diagnostics)
  fbmr_add_script_test(NAME pipeline_${t} SCRIPT tests/pipelines/${t}_test.sh TIMEOUT 400)
endforeach()

# Validation tier: minutes each, out of the default run (scripts/test.sh -L long runs them).
fbmr_add_script_test(NAME pipeline_paper_bed_pack SCRIPT tests/pipelines/paper_bed_pack_test.sh
                     TIMEOUT 3600 LABELS long)
fbmr_add_script_test(NAME pipeline_bubbling_small SCRIPT tests/pipelines/bubbling_small_test.sh
                     TIMEOUT 3600 LABELS long)
fbmr_add_script_test(NAME pipeline_umf_sweep SCRIPT tests/pipelines/umf_sweep_test.sh
                     TIMEOUT 3600 LABELS long)
fbmr_add_script_test(NAME pipeline_accuracy_knobs SCRIPT tests/pipelines/accuracy_knobs_test.sh
                     TIMEOUT 3600 LABELS long)
fbmr_add_script_test(NAME pipeline_study_slurm SCRIPT tests/pipelines/study_slurm_test.sh
                     TIMEOUT 1200 LABELS long)
fbmr_add_script_test(NAME pipeline_accuracy_slurm SCRIPT tests/pipelines/accuracy_slurm_test.sh
                     TIMEOUT 1200 LABELS long)
add_test(NAME stationarity COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/pipelines/stationarity_test.py)
add_test(NAME frame1_question
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/pipelines/frame1_question_test.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/frame1_question)
