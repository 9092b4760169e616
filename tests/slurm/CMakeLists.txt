# A sharded campaign as a job array on a single-node Slurm cluster started for the test
# (scripts/slurm_cluster.sh); its merged runs.csv must equal a single-machine run byte for byte.
# Skipped (exit 77) when not root or when slurm-wlm / munge are missing. RUN_SERIAL: it needs
# both cores and measures its own wall time. Also labelled slow, which keeps it out of the
# sanitizer pass of scripts/test.sh (`ctest -LE slow`): it tests the scheduler round trip, and
# the sanitized binary is already exercised by the campaign CLI tests.
add_test(NAME slurm_campaign_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign_test.sh $<TARGET_FILE:rotorftc> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_campaign_test PROPERTIES
  LABELS "slurm;slow" SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
