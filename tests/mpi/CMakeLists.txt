# patchlight under mpirun (tests/mpi/mpi_test.py): output bytes equal to one process for any
# number of ranks and either tile assignment, for renders and studies. Only in builds with MPI.
#
# The environment keeps Open MPI on this machine and lets it run in containers: root allowed
# (both variables are needed), more ranks than cores (oversubscribed), shared memory between
# ranks and no TCP transport (btl self,vader), single-copy off (it needs CAP_SYS_PTRACE), the
# runtime's own channel on loopback only. MPICH ignores these and needs none of them for a
# single-node run. One MPI test at a time (RESOURCE_LOCK): -np 4 on two cores is slow already.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  return()
endif()
set(PATCHLIGHT_MPI_TEST_ENV
  OMPI_ALLOW_RUN_AS_ROOT=1
  OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  OMPI_MCA_rmaps_base_oversubscribe=1
  OMPI_MCA_btl=self,vader
  OMPI_MCA_btl_vader_single_copy_mechanism=none
  OMPI_MCA_oob_tcp_if_include=lo
  "PATCHLIGHT_OIIO_MODULE=$<TARGET_FILE:patchlight_oiio>"
  "PATCHLIGHT_EXR_MODULE=$<TARGET_FILE:patchlight_exr>")
# case, ranks it uses at most, timeout (seconds; each mpirun costs ~1 s of start-up here)
foreach(spec "render-png;4;120" "render-exr;4;120" "render-modes;3;120" "study;3;90" "frames;6;120" "threads;2;60" "module;2;60")
  list(GET spec 0 name)
  list(GET spec 1 ranks)
  list(GET spec 2 timeout)
  add_test(NAME mpi_${name}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.py ${name}
                   $<TARGET_FILE:patchlight> ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG}
                   ${MPIEXEC_PREFLAGS})
  set_tests_properties(mpi_${name} PROPERTIES
                       ENVIRONMENT "${PATCHLIGHT_MPI_TEST_ENV}"
                       RESOURCE_LOCK mpi
                       PROCESSORS ${ranks}
                       TIMEOUT ${timeout}
                       LABELS mpi)
endforeach()
