# Rewriting its report, plansim-bench-planner keeps the sections after its
# own: the other benches' figures, written up by hand (docs/benchmarks.md).
# Run by CTest with -DBENCH=<the bench> -DREPORT=<a scratch file>.
file(WRITE ${REPORT} "# Planner benchmarks\n\nold\n\n## Benchmark set\n\nold rows\n\n"
                     "## Web viewer\n\nwritten by hand\n\n## Campaigns\n\nthis too\n")
execute_process(COMMAND ${BENCH} --output ${REPORT} --benchmarks ${REPORT}.absent --exam-rooms 5
                        --time-limit 5
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plansim-bench-planner exited with ${rc}")
endif()
file(READ ${REPORT} text)
string(FIND "${text}" "## Exam reminder, scaled" exam)
string(FIND "${text}" "\n## Web viewer\n\nwritten by hand\n\n## Campaigns\n\nthis too\n" hand)
string(FIND "${text}" "old rows" old)
if(exam EQUAL -1 OR hand LESS exam OR NOT old EQUAL -1)
  message(FATAL_ERROR "the sections written by hand were not kept after the bench's own:\n${text}")
endif()
