# CLI tests of `plateau schemes`, `plateau study sampling` and `plateau stress`.
# Exit statuses are checked through sh: the output ends with "exit=N".
set(_out ${CMAKE_CURRENT_BINARY_DIR}/sampling_out)
file(MAKE_DIRECTORY ${_out})

function(plateau_sampling_cli_test name regex)
  string(JOIN " " _args ${ARGN})
  add_test(NAME ${name} COMMAND sh -c "\"$<TARGET_FILE:plateau>\" ${_args} 2>&1; echo exit=$?")
  set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}" LABELS cli TIMEOUT 300)
endfunction()

plateau_sampling_cli_test(cli.schemes.lists_every_scheme
  "full.*uniformN.*plainN.*rgb1.*rgb2.*rgbK.*wavenumberN.*gaussN.*heroN.*designed:NAME.*incoherent.*fourier.*fourier-table.*lut.*adaptive:TOL.*exit=0"
  schemes)

plateau_sampling_cli_test(cli.study.sampling_json
  "rgb2 .*fourier-table .*hero4:4 .*adaptive:1 .*bound holds.*wrote JSON.*exit=0"
  study sampling --schemes rgb2,fourier-table,hero4:4,adaptive:1 --thickness 0:1000:50 --angles 0,45 --repeats 1
  --json ${_out}/sampling.json --csv ${_out}/sampling.csv)
plateau_sampling_cli_test(cli.study.sampling_stack_tracked
  "3 films, polarisation tracked.*polarisation tracked vs averaged.*exit=0"
  study sampling --schemes full,gauss16,lut:8,9,4000 --thickness 0:600:100 --angles 60 --stack 3
  --polarisation tracked --repeats 1)
plateau_sampling_cli_test(cli.study.sampling_png
  "wrote PNG.*exit=0"
  study sampling --schemes rgb2,uniform41 --thickness 0:500:10 --angles 0 --repeats 1 --png ${_out}/sampling.png)

plateau_sampling_cli_test(cli.stress.short_run_is_stable
  "stable \\(no NaN/Inf, all in \\[0,1\\]\\): yes.*exit=0"
  stress --samples 100000 --json ${_out}/stress.json)

# Bad options: one clear line naming the option and the value, exit status 2.
plateau_sampling_cli_test(cli.study.bad_scheme "--schemes: 'bogus': unknown scheme.*exit=2" study sampling --schemes bogus)
plateau_sampling_cli_test(cli.schemes.markdown_table "^\\| spec \\| family \\| nodes.*\\| `plainN` \\| path \\| N \\|.*exit=0"
  schemes --markdown)
# Exact names: a near miss is one error line with the nearest family, not another scheme.
plateau_sampling_cli_test(cli.study.near_miss_scheme
  "--schemes: 'gaussian8': unknown scheme \\(did you mean gaussN\\? run 'plateau schemes' for the list\\)\nexit=2"
  study sampling --schemes gaussian8)
plateau_sampling_cli_test(cli.study.bad_hero "--schemes \\(heroN\\).*exit=2" study sampling --schemes hero0)
plateau_sampling_cli_test(cli.study.bad_tolerance "TOL must be in.*exit=2" study sampling --schemes adaptive:0)
plateau_sampling_cli_test(cli.study.bad_lut "lut:DU,NCOS,UMAX.*exit=2" study sampling --schemes lut:1,2)
plateau_sampling_cli_test(cli.study.bad_thickness "--thickness: '5:1:1'.*exit=2" study sampling --thickness 5:1:1)
plateau_sampling_cli_test(cli.study.bad_angle "--angles: '95'.*exit=2" study sampling --angles 0,95)
plateau_sampling_cli_test(cli.study.bad_stack "--stack: '0'.*exit=2" study sampling --stack 0)
plateau_sampling_cli_test(cli.study.bad_polarisation "--polarisation: 'both'.*exit=2" study sampling --polarisation both)
plateau_sampling_cli_test(cli.study.bad_illuminant "--illuminant.*exit=2" study sampling --illuminant F2)
plateau_sampling_cli_test(cli.study.bad_output_dir "--json: '/nonexistent-dir/x.json'.*exit=2"
  study sampling --json /nonexistent-dir/x.json)
plateau_sampling_cli_test(cli.study.needs_a_study "A subcommand is required.*exit=2" study)
plateau_sampling_cli_test(cli.study.unknown_option "--bogus.*exit=2" study sampling --bogus)
plateau_sampling_cli_test(cli.stress.bad_samples "--samples: '0'.*exit=2" stress --samples 0)
plateau_sampling_cli_test(cli.stress.bad_seed "--seed: 'x'.*exit=2" stress --seed x)
