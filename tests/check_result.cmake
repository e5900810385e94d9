# Plans on a shipped scenario with the carrt CLI and checks the result file with
# the independent checker tools/check_result.py; fails if either step fails.
#   cmake -DCARRT=... -DPYTHON=... -DCHECKER=... -DSOURCE_DIR=... -DOUT_DIR=... -P check_result.cmake
foreach(var CARRT PYTHON CHECKER SOURCE_DIR OUT_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_result.cmake: -D${var}=... is required")
  endif()
endforeach()

function(plan_and_check scenario planner out)
  execute_process(
    COMMAND "${CARRT}" plan "scenarios/${scenario}" --planner ${planner} --iterations 2000
            --time 100 --seed 3 --out "${OUT_DIR}/${out}"
    WORKING_DIRECTORY "${SOURCE_DIR}"
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "carrt plan scenarios/${scenario} --planner ${planner} failed (${rc})")
  endif()
  execute_process(
    COMMAND "${PYTHON}" "${CHECKER}" "scenarios/${scenario}" "${OUT_DIR}/${out}"
    WORKING_DIRECTORY "${SOURCE_DIR}"
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_result.py scenarios/${scenario} ${OUT_DIR}/${out} failed (${rc})")
  endif()
endfunction()

plan_and_check(p1o-s2.json carrt-w check_p1o.json)
plan_and_check(p2-s3.json carrt-m check_p2.json)
# Nao arms (P3): one single-arm and one dual-arm scenario, checked with the checker's
# own arm model (tools/nao_arm.py): limits, collisions, energy.
plan_and_check(p3-s1-1arm.json rrtstar check_p3_s1_1arm.json)
plan_and_check(p3-s2-2arm.json carrt-w check_p3_s2_2arm.json)
plan_and_check(p3-toy-2arm.json rrt check_p3_toy_2arm.json)
