# plateau film over ranges and lists: CSV/JSON columns, grid order (thickness slowest,
# wavelength fastest), each row equal to the single-point result, and bad values named.

plateau_cli_test(film_batch_stdout_csv EXIT 0
  STDOUT "^thickness_nm,angle_deg,wavelength_nm,Rs,Rp,Ts,Tp,R,T\n0,0,500,0,0,1,1,0,1\n0,0,600,0,0,1,1,0,1\n0,45,500,"
  ARGS film --thickness 0:10:5 --angle 0,45 --wavelength 500,600)
# The quarter-wave film of film_quarter_wave: the batch row carries the same R (0.0771...).
plateau_cli_test(film_batch_row_equals_single_point EXIT 0
  STDOUT "\n103\\.3834586466165[0-9]*,0,550,0\\.0771[0-9]+,0\\.0771[0-9]+,0\\.9228[0-9]+,0\\.9228[0-9]+,0\\.0771[0-9]+,0\\.9228[0-9]+\n"
  ARGS film --thickness 103.38345864661654 --angle 0 --wavelength 540,550,560 --ior 1.33)
plateau_cli_test(film_batch_csv_file EXIT 0 STDOUT "film: 12 evaluations \\(thickness x angle x wavelength: 3 x 2 x 2\\).*wrote CSV f.csv"
  EXISTS f.csv ARGS film --thickness 0:10:5 --angle 0,45 --wavelength 500,600 --csv f.csv)
plateau_cli_test(film_batch_json_file EXIT 0 STDOUT "wrote JSON f.json" EXISTS f.json
  ARGS film --thickness 0:1000:1 --angle 0:90:45 --wavelength 380:780:10 --ior water --json f.json)
plateau_cli_test(film_batch_json_stdout EXIT 0
  STDOUT "^{\n  \"columns\": \\[\"thickness_nm\", \"angle_deg\", \"wavelength_nm\", \"Rs\", \"Rp\", \"Ts\", \"Tp\", \"R\", \"T\"\\],\n  \"ior\": \"1.33\",\n  \"count\": 2,\n  \"rows\": \\[\n    \\[0,90,500,0,0,1,1,0,1\\],\n    \\[10,90,500,1,1,0,0,1,0\\]\n  \\]\n}"
  ARGS film --thickness 0,10 --angle 90 --wavelength 500 --json)
plateau_cli_test(film_batch_bad_angle EXIT 2 STDERR "--angle: '95'" NOT_EXISTS f.csv
  ARGS film --thickness 0:10:5 --angle 0,95 --wavelength 500 --csv f.csv)
plateau_cli_test(film_batch_bad_range EXIT 2 STDERR "--thickness: '0:2e6': values must be in \\[0, 1000000\\] nm"
  NOT_EXISTS f.csv ARGS film --thickness 0:2e6 --wavelength 500 --csv f.csv)
plateau_cli_test(film_batch_reversed_range EXIT 2 STDERR "--wavelength: '780:380'" NOT_EXISTS f.csv
  ARGS film --thickness 100 --wavelength 780:380 --csv f.csv)
plateau_cli_test(film_batch_too_many EXIT 2 STDERR "more than 1e8" NOT_EXISTS f.csv
  ARGS film --thickness 0:1e6:0.01 --wavelength 380:780:1 --csv f.csv)
plateau_cli_test(film_batch_missing_directory EXIT 2 STDERR "--csv: 'nodir/f.csv'"
  ARGS film --thickness 0:10:5 --wavelength 500 --csv nodir/f.csv)
