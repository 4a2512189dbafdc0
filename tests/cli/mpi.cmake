# MPI: renders split across ranks are bit-identical to the single-process render; a failing rank
# fails the run with its message; sequences split by frames. Open MPI refuses to run as root
# without these two variables (CI runs as root).
if(NOT PLATEAU_WITH_MPI OR NOT PLATEAU_MPIEXEC)
  return()
endif()
find_program(PLATEAU_IDIFF idiff)
# HWLOC_COMPONENTS=-gl: mpirun's hwloc would otherwise connect to the X displays :0 to :9 looking
# for GPUs, among them the Xvfb of a figure test running beside it, and mpirun exits with "X
# connection broken" when that Xvfb goes away in the middle.
set(_mpienv OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
    HWLOC_COMPONENTS=-gl)
set(_mpidir ${PLATEAU_CLI_WORK}/mpi)
set(_args render --preset hypercube --size 200x112 --quiet --set output.png= --set render.threads=1
  --set "output.aovs=[\"thickness_nm\",\"hits\",\"depth\",\"film_id\",\"normal\"]")

add_test(NAME mpi.render_np1 COMMAND $<TARGET_FILE:plateau> ${_args} --out ${_mpidir}/np1)
foreach(k 2 3)
  add_test(NAME mpi.render_np${k} COMMAND ${PLATEAU_MPIEXEC} -np ${k} --oversubscribe $<TARGET_FILE:plateau> ${_args} --out ${_mpidir}/np${k})
  set_tests_properties(mpi.render_np${k} PROPERTIES ENVIRONMENT "${_mpienv}" PASS_REGULAR_EXPRESSION "MPI: ${k} ranks"
    FIXTURES_SETUP mpi_np${k} LABELS mpi TIMEOUT 300)
  if(PLATEAU_IDIFF)
    add_test(NAME mpi.bit_identical_np${k} COMMAND ${PLATEAU_IDIFF} -fail 0 -warn 0 ${_mpidir}/np1/hypercube.exr ${_mpidir}/np${k}/hypercube.exr)
    set_tests_properties(mpi.bit_identical_np${k} PROPERTIES FIXTURES_REQUIRED "mpi_np1;mpi_np${k}" LABELS mpi)
  endif()
endforeach()
set_tests_properties(mpi.render_np1 PROPERTIES FIXTURES_SETUP mpi_np1 LABELS mpi)

# A rank that fails mid-render ends the run with its error, not a hang (the timeout would catch one).
add_test(NAME mpi.failing_rank_fails_the_run COMMAND ${PLATEAU_MPIEXEC} -np 2 --oversubscribe $<TARGET_FILE:plateau> ${_args} --out ${_mpidir}/fail)
set_tests_properties(mpi.failing_rank_fails_the_run PROPERTIES ENVIRONMENT "${_mpienv};PLATEAU_TEST_FAIL_RANK=1"
  PASS_REGULAR_EXPRESSION "rank 1 of 2\\): error: injected failure" LABELS mpi TIMEOUT 60)
add_test(NAME mpi.failing_rank_exit_status COMMAND ${PLATEAU_MPIEXEC} -np 2 --oversubscribe $<TARGET_FILE:plateau> ${_args} --out ${_mpidir}/fail2)
set_tests_properties(mpi.failing_rank_exit_status PROPERTIES ENVIRONMENT "${_mpienv};PLATEAU_TEST_FAIL_RANK=1" WILL_FAIL TRUE LABELS mpi TIMEOUT 60)

# A short swirl of the 120-cell (a fast check): 48 frames at 480x270, PNG only,
# frames split across 2 ranks (rank 1 renders the even frames); the first three frames equal a
# single-process render of them (a frame depends only on its number). Label long: under the
# sanitizers the 48 frames keep both cores of a 2-core machine busy for about 4 minutes (more
# than 10 on a busy one, hence the time limit), so scripts/run-sanitizers.sh leaves these tests
# out unless PLATEAU_SANITIZER_LONG=1; the release run always has them.
set(_swirl render --preset 120cell --size 480x270 --quiet --frames 48 --rotate4d-per-frame xw:0.75,yw:0.5 --drift 0.002
  --set output.exr= --set render.threads=1)
add_test(NAME mpi.swirl_48_frames_np2 COMMAND ${PLATEAU_MPIEXEC} -np 2 --oversubscribe $<TARGET_FILE:plateau> ${_swirl} --out ${_mpidir}/swirl2 --overwrite)
set_tests_properties(mpi.swirl_48_frames_np2 PROPERTIES ENVIRONMENT "${_mpienv}" PASS_REGULAR_EXPRESSION "done: 48 frames"
  FIXTURES_SETUP mpi_swirl2 LABELS "mpi;long" TIMEOUT 1800)
string(REPLACE "--frames;48" "--frames;3" _swirl3 "${_swirl}")
add_test(NAME mpi.swirl_first_frames_np1 COMMAND $<TARGET_FILE:plateau> ${_swirl3} --out ${_mpidir}/swirl1 --overwrite)
set_tests_properties(mpi.swirl_first_frames_np1 PROPERTIES FIXTURES_SETUP mpi_swirl1 LABELS "mpi;long" TIMEOUT 600)
if(PLATEAU_IDIFF)
  foreach(f 0001 0002 0003)
    add_test(NAME mpi.swirl_frame_${f}_identical COMMAND ${PLATEAU_IDIFF} -fail 0 -warn 0
      ${_mpidir}/swirl1/120cell.${f}.png ${_mpidir}/swirl2/120cell.${f}.png)
    set_tests_properties(mpi.swirl_frame_${f}_identical PROPERTIES FIXTURES_REQUIRED "mpi_swirl1;mpi_swirl2" LABELS "mpi;long")
  endforeach()
endif()

# study images under MPI: every render is split by tiles; the errors equal the single-process run
# (regression value: uniform16's mean 0.037 is what one process prints for this anti-aliased scene).
add_test(NAME mpi.study_images_np2 COMMAND ${PLATEAU_MPIEXEC} -np 2 --oversubscribe $<TARGET_FILE:plateau> study images
  --preset hypercube --size 96x54 --repeats 1 --schemes uniform16,rgb2)
set_tests_properties(mpi.study_images_np2 PROPERTIES ENVIRONMENT "${_mpienv}" LABELS mpi TIMEOUT 300
  PASS_REGULAR_EXPRESSION "2 MPI ranks.*uniform16 +16 .* 0\\.037 .*rgb2 +6 ")

# study sampling under MPI: the grid is split across ranks; the CSV equals the one-process CSV.
set(_sargs study sampling --schemes rgb2,uniform41,hero8,lut --thickness 0:2000:10 --angles 0,60 --repeats 1)
add_test(NAME mpi.study_sampling_np1 COMMAND $<TARGET_FILE:plateau> ${_sargs} --csv ${_mpidir}/sampling_np1.csv)
set_tests_properties(mpi.study_sampling_np1 PROPERTIES FIXTURES_SETUP mpi_sampling1 LABELS mpi)
add_test(NAME mpi.study_sampling_np3 COMMAND ${PLATEAU_MPIEXEC} -np 3 --oversubscribe $<TARGET_FILE:plateau> ${_sargs}
  --csv ${_mpidir}/sampling_np3.csv)
set_tests_properties(mpi.study_sampling_np3 PROPERTIES ENVIRONMENT "${_mpienv}" FIXTURES_SETUP mpi_sampling3 LABELS mpi TIMEOUT 300)
add_test(NAME mpi.study_sampling_identical COMMAND ${CMAKE_COMMAND} -E compare_files ${_mpidir}/sampling_np1.csv ${_mpidir}/sampling_np3.csv)
set_tests_properties(mpi.study_sampling_identical PROPERTIES FIXTURES_REQUIRED "mpi_sampling1;mpi_sampling3" LABELS mpi)

# Transfers of any size: lengths travel as 64-bit counts and data in pieces (2^28 elements;
# PLATEAU_TEST_MPI_CHUNK=1000 makes every gather and frame cross many piece boundaries). The
# image stays bit-identical, and the film-hit count, carried as an integer, equals the
# single-process count exactly.
add_test(NAME mpi.render_np2_small_pieces COMMAND ${CMAKE_COMMAND}
  -DMPIEXEC=${PLATEAU_MPIEXEC} -DPLATEAU=$<TARGET_FILE:plateau> -DOUT=${_mpidir}/pieces
  "-DARGS=${_args}" -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi_same_hits.cmake)
set_tests_properties(mpi.render_np2_small_pieces PROPERTIES
  ENVIRONMENT "${_mpienv};PLATEAU_TEST_MPI_CHUNK=1000" FIXTURES_SETUP mpi_pieces LABELS mpi TIMEOUT 300)
if(PLATEAU_IDIFF)
  add_test(NAME mpi.bit_identical_small_pieces COMMAND ${PLATEAU_IDIFF} -fail 0 -warn 0
    ${_mpidir}/np1/hypercube.exr ${_mpidir}/pieces/np2/hypercube.exr)
  set_tests_properties(mpi.bit_identical_small_pieces PROPERTIES FIXTURES_REQUIRED "mpi_np1;mpi_pieces" LABELS mpi)
endif()

# Under LeakSanitizer (scripts/run-sanitizers.sh) the MPI tests unwind every allocation with the
# slow unwinder: Open MPI and its components are built without frame pointers, so the fast
# unwinder stops after one frame, inside the library, and a block Open MPI keeps until exit (the
# PMIx and ORTE state of MPI_Init, strings of MPI_Finalize) had no frame that scripts/lsan.supp
# could name. The slow stacks reach libmpi / libopen-rte / libopen-pal (MPI_Init, MPI_Finalize),
# which the suppressions name, and Plateau's own frames. Not for every test: under Mesa's JIT
# (llvmpipe registers its code's unwind tables) the slow unwinder deadlocks in libgcc.
# Several of these tests pass on a regular expression of their output, which ignores the exit
# status; a sanitizer report fails them explicitly.
get_property(_cli_tests DIRECTORY PROPERTY TESTS)
foreach(_t IN LISTS _cli_tests)
  if(_t MATCHES "^mpi\\.")
    set_property(TEST ${_t} APPEND PROPERTY ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
    set_property(TEST ${_t} PROPERTY FAIL_REGULAR_EXPRESSION "ERROR: [A-Za-z]+Sanitizer|runtime error: ")
  endif()
endforeach()
