# Google Benchmark programs (speed is measured here, never in unit tests).
add_executable(bench_film_kernel film_kernel_bench.cpp)
target_link_libraries(bench_film_kernel PRIVATE plateau::core plateau_compile_options benchmark::benchmark benchmark::benchmark_main)

add_executable(bench_schemes schemes_bench.cpp)
target_link_libraries(bench_schemes PRIVATE plateau::core plateau_compile_options benchmark::benchmark benchmark::benchmark_main)
add_executable(bench_geometry geometry_bench.cpp)
target_link_libraries(bench_geometry PRIVATE plateau::core plateau_compile_options benchmark::benchmark benchmark::benchmark_main)

add_executable(bench_vertex_colours vertex_colours_bench.cpp)
target_link_libraries(bench_vertex_colours PRIVATE plateau::core plateau_compile_options benchmark::benchmark benchmark::benchmark_main)

add_executable(bench_render render_bench.cpp)
target_link_libraries(bench_render PRIVATE plateau::core plateau_compile_options benchmark::benchmark benchmark::benchmark_main)
