# The HIL rig (label hil): the simulated robot played onto vcan buses in real time, legato
# estimating, a controller reading its shared memory. Run inside the qemu VM (make test-hil).
set(RIG ${CMAKE_CURRENT_SOURCE_DIR})
set(RIG_WORK ${CMAKE_BINARY_DIR}/hil_rig)
foreach(t estimate canopen faults can_utils link)
  add_test(NAME hil_rig_${t} COMMAND bash ${RIG}/test_${t}.sh ${CMAKE_BINARY_DIR}/bin ${RIG_WORK}/${t})
  set_tests_properties(hil_rig_${t} PROPERTIES LABELS hil TIMEOUT 300 RUN_SERIAL ON)
endforeach()
# VO from legato-perception (in a network namespace of its own) to legato on the buses; the
# player renders the camera ahead (about a minute in the emulated VM).
if(LEGATO_BUILD_PERCEPTION)
  add_test(NAME hil_rig_vo COMMAND bash ${RIG}/test_vo.sh ${CMAKE_BINARY_DIR}/bin ${RIG_WORK}/vo)
  set_tests_properties(hil_rig_vo PROPERTIES LABELS hil TIMEOUT 600 RUN_SERIAL ON)
  # AICP from legato-perception, alone and with the VO (the whole system, Table II's last row).
  foreach(mode aicp vo-aicp)
    string(REPLACE "-" "_" name ${mode})
    add_test(NAME hil_rig_${name}
             COMMAND bash ${RIG}/test_aicp.sh ${CMAKE_BINARY_DIR}/bin ${RIG_WORK}/${name} ${mode})
    set_tests_properties(hil_rig_${name} PROPERTIES LABELS hil TIMEOUT 900 RUN_SERIAL ON)
  endforeach()
  # With the VO and AICP together: label manual, out of make test, for CI time (about 10 minutes
  # of VM). Its drift was 2.6-4.6 cm/m while the perception process ran at SCHED_FIFO and tripped
  # RT throttling; under SCHED_OTHER 1.35 (hil_tests/vm/README.md, docs/aicp.md).
  set_tests_properties(hil_rig_vo_aicp PROPERTIES LABELS manual)
endif()
# legato with its link on, against a perception stand-in: in the one-CPU emulated VM the link's
# threads and the stand-in starve behind the 500 Hz rig (SCHED_FIFO) and corrections expire
# unacknowledged now and then (it passed 3 of 6 clean runs). Label manual: not in make test; run
# it by hand in the VM (hil_tests/vm/README.md), with KVM, or on the robot's computer.
set_tests_properties(hil_rig_link PROPERTIES LABELS manual)
