# plateau --help/--version, film, color delta-e, chart.

plateau_cli_test(help EXIT 0 STDOUT "film.*color.*chart" ARGS --help)
plateau_cli_test(version EXIT 0 STDOUT "^plateau [0-9]+\\.[0-9]+\\.[0-9]+" ARGS --version)
find_package(Git QUIET)
add_test(NAME cli.version_names_the_sources_built COMMAND ${CMAKE_COMMAND} -DPLATEAU=$<TARGET_FILE:plateau>
  "-DGIT=${GIT_EXECUTABLE}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/version_check.cmake)
set_tests_properties(cli.version_names_the_sources_built PROPERTIES LABELS cli
  SKIP_REGULAR_EXPRESSION "version: skipped")
plateau_cli_test(unknown_subcommand EXIT 2 STDERR "unknown subcommand 'bogus'" ARGS bogus)
plateau_cli_test(no_subcommand EXIT 2 STDERR "subcommand is required" ARGS)

# film: 17 significant digits; JSON with exactly the six keys.
plateau_cli_test(film_quarter_wave EXIT 0
  STDOUT "R  0\\.0771[0-9]+"
  ARGS film --thickness 103.38345864661654 --angle 0 --wavelength 550 --ior 1.33)
plateau_cli_test(film_json EXIT 0
  STDOUT "^{\n  \"Rs\": [^\n]+,\n  \"Rp\": [^\n]+,\n  \"Ts\": [^\n]+,\n  \"Tp\": [^\n]+,\n  \"R\": [^\n]+,\n  \"T\": [^\n]+\n}"
  ARGS film --thickness 250 --angle 30 --wavelength 500 --ior water --json)
plateau_cli_test(film_zero_thickness EXIT 0 STDOUT "Rs 0\nRp 0\nTs 1\nTp 1" ARGS film --thickness 0 --wavelength 500)
plateau_cli_test(film_grazing EXIT 0 STDOUT "Rs 1\nRp 1\n" ARGS film --thickness 10 --angle 90 --wavelength 500)
plateau_cli_test(film_bad_angle EXIT 2 STDERR "--angle: '95'" ARGS film --thickness 100 --angle 95 --wavelength 500)
plateau_cli_test(film_bad_wavelength EXIT 2 STDERR "--wavelength: '0'" ARGS film --thickness 100 --wavelength 0)
plateau_cli_test(film_negative_thickness EXIT 2 STDERR "--thickness: '-5'" ARGS film --thickness -5 --wavelength 500)
plateau_cli_test(film_bad_ior EXIT 2 STDERR "--ior: 'foo'" ARGS film --thickness 100 --wavelength 500 --ior foo)

# color delta-e: Sharma et al. (2005) pair 1 = 2.0425.
plateau_cli_test(delta_e_sharma_pair1 EXIT 0 STDOUT "^2\\.042"
  ARGS color delta-e --lab1 50,2.6772,-79.7751 --lab2 50,0,-82.7485)
plateau_cli_test(delta_e_cie1976 EXIT 0 STDOUT "^5\n" ARGS color delta-e --lab1 50,0,0 --lab2 53,4,0 --method CIE1976)
plateau_cli_test(delta_e_bad_lab EXIT 2 STDERR "--lab1: '50,2'" ARGS color delta-e --lab1 50,2 --lab2 50,0,0)
plateau_cli_test(delta_e_bad_method EXIT 2 STDERR "--method: 'CMC'" ARGS color delta-e --lab1 50,0,0 --lab2 50,0,0 --method CMC)

# chart: outputs, columns, and no file written on any bad value.
plateau_cli_test(chart_outputs EXIT 0 STDOUT "rgb2 +angle +0 deg: dE00 vs full mean"
  EXISTS c.csv c.png c.exr
  ARGS chart --thickness 0:1500:5 --angles 0,45 --csv c.csv --png c.png --exr c.exr)
plateau_cli_test(chart_csv_columns EXIT 0 EXISTS c.csv
  ARGS chart --thickness 0:100:50 --schemes full,rgb1,rgb2,uniform41 --csv c.csv)
foreach(bad
    "thickness_negative|--thickness|-5"
    "thickness_reversed|--thickness|1500:0:1"
    "thickness_zero_step|--thickness|0:10:0"
    "angle_95|--angles|95"
    "scheme_unknown|--schemes|full,foo"
    "ior_foo|--ior|foo"
    "illuminant_bad|--illuminant|D50"
    "observer_bad|--observer|1976"
    "exposure_bad|--exposure|bright")
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 tag)
  list(GET parts 1 opt)
  list(GET parts 2 val)
  plateau_cli_test(chart_bad_${tag} EXIT 2 STDERR "error: ${opt}: '"
    NOT_EXISTS c.csv c.png c.exr
    ARGS chart ${opt} ${val} --csv c.csv --png c.png --exr c.exr)
endforeach()
plateau_cli_test(chart_missing_directory EXIT 2 STDERR "--png: 'nodir/c.png': directory 'nodir' does not exist"
  NOT_EXISTS c.csv ARGS chart --csv c.csv --png nodir/c.png)
plateau_cli_test(chart_no_output EXIT 2 STDERR "no output requested" ARGS chart)
