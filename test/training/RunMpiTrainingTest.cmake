# Trains the same small model with 1 process and with `mpirun -np 2`, then compares the models.
# The batch's gradient sum is associated differently (per-process partial sums, then the
# all-reduce), so the two agree to float rounding, not bit for bit: compare_models accepts a
# largest parameter difference of 1e-4 (relative to max(1, |w|)).
set(common --data ${SIM}/train --val-data ${SIM}/val --model B --filters 4 --epochs 4
           --hnm-every 2 --val-every 4 --seed 5 --threads 1)
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${TRAIN} ${common} --out ${OUT}/np1 RESULT_VARIABLE rc1 OUTPUT_VARIABLE o1
                ERROR_VARIABLE e1)
if(NOT rc1 EQUAL 0)
  message(FATAL_ERROR "1-process run failed (${rc1}): ${o1} ${e1}")
endif()
execute_process(COMMAND ${MPIEXEC} --oversubscribe -np 2 ${TRAIN} ${common} --out ${OUT}/np2
                RESULT_VARIABLE rc2 OUTPUT_VARIABLE o2 ERROR_VARIABLE e2)
if(NOT rc2 EQUAL 0)
  message(FATAL_ERROR "2-process run failed (${rc2}): ${o2} ${e2}")
endif()
if(NOT o2 MATCHES "2 process\\(es\\)")
  message(FATAL_ERROR "mpirun did not give the trainer 2 processes: ${o2}")
endif()
execute_process(COMMAND ${COMPARE} ${OUT}/np1/last.v3dmodel ${OUT}/np2/last.v3dmodel 1e-4
                RESULT_VARIABLE rc3 OUTPUT_VARIABLE o3 ERROR_VARIABLE e3)
message("${o3}${e3}")
if(NOT rc3 EQUAL 0)
  message(FATAL_ERROR "the 2-process model differs from the 1-process model")
endif()
