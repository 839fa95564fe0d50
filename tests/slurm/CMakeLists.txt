# slurm_batch.sbatch as a job array on a real one-node Slurm cluster, started for the test by
# slurm_cluster.sh (its own config, ports and folders; stopped by PID afterwards). Skips
# (exit 77) when not root or when the daemons do not come up in time. Label: slurm.
if(TARGET motionopt)
  add_test(NAME slurm_batch_array
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh
            /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm_batch_test.py
            --motionopt $<TARGET_FILE:motionopt> --source ${PROJECT_SOURCE_DIR}
            --shared ${MOTIONOPT_SHARED_DIR})
  set_tests_properties(slurm_batch_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77
                       TIMEOUT 600)
endif()
